#include "haptics/device_profile.h"

#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hapnav::haptics {
namespace {

// Columns from max force to workspace radius: docs/design.md §6. From handle mass on: hapnav's plausible
// PHANToM-class values (see the header), not datasheet figures.
const std::array<DeviceProfile, 4>& Table() {
  static const std::array<DeviceProfile, 4> table = {{
      {.name = "touch",
       .max_force_N = 3.3,
       .continuous_force_N = 0.88,
       .max_torque_N_m = std::nullopt,
       .max_stiffness_N_per_m = 400.0,
       .max_angular_stiffness_N_m_per_rad = std::nullopt,
       .max_damping_N_s_per_m = 4.0,
       .workspace_radius_m = 0.075,
       .handle_mass_kg = 0.045,
       .viscous_friction_N_s_per_m = 0.005,
       .coulomb_friction_N = 0.05,
       .encoder_resolution_m = 0.055e-3,
       .force_rate_limit_N_per_s = 1000.0},
      {.name = "omni",
       .max_force_N = 3.3,
       .continuous_force_N = std::nullopt,
       .max_torque_N_m = std::nullopt,
       .max_stiffness_N_per_m = 700.0,
       .max_angular_stiffness_N_m_per_rad = std::nullopt,
       .max_damping_N_s_per_m = 5.0,
       .workspace_radius_m = 0.10,
       .handle_mass_kg = 0.045,
       .viscous_friction_N_s_per_m = 0.005,
       .coulomb_friction_N = 0.05,
       .encoder_resolution_m = 0.055e-3,
       .force_rate_limit_N_per_s = 1000.0},
      {.name = "desktop",
       .max_force_N = 7.9,
       .continuous_force_N = std::nullopt,
       .max_torque_N_m = std::nullopt,
       .max_stiffness_N_per_m = 1000.0,
       .max_angular_stiffness_N_m_per_rad = std::nullopt,
       .max_damping_N_s_per_m = 5.0,
       .workspace_radius_m = 0.10,
       .handle_mass_kg = 0.045,
       .viscous_friction_N_s_per_m = 0.004,
       .coulomb_friction_N = 0.03,
       .encoder_resolution_m = 0.023e-3,
       .force_rate_limit_N_per_s = 2000.0},
      {.name = "premium15_6dof",
       .max_force_N = 8.5,
       .continuous_force_N = std::nullopt,
       .max_torque_N_m = 0.188,
       .max_stiffness_N_per_m = 800.0,
       .max_angular_stiffness_N_m_per_rad = 0.3,
       .max_damping_N_s_per_m = 5.0,
       .workspace_radius_m = 0.12,
       .handle_mass_kg = 0.10,
       .viscous_friction_N_s_per_m = 0.004,
       .coulomb_friction_N = 0.04,
       .encoder_resolution_m = 0.03e-3,
       .force_rate_limit_N_per_s = 2500.0},
  }};
  return table;
}

[[noreturn]] void Fail(std::string_view context, const DeviceProfile& p, std::string_view field, std::string_view rule,
                       double value) {
  std::ostringstream msg;
  msg << context << ": profile '" << p.name << "': " << field << " must be " << rule << ", got " << value;
  throw std::invalid_argument(msg.str());
}

void RequirePositive(std::string_view context, const DeviceProfile& p, std::string_view field, double v) {
  if (!std::isfinite(v) || v <= 0.0) Fail(context, p, field, "finite and > 0", v);
}

void RequireNonNegative(std::string_view context, const DeviceProfile& p, std::string_view field, double v) {
  if (!std::isfinite(v) || v < 0.0) Fail(context, p, field, "finite and >= 0", v);
}

}  // namespace

std::span<const DeviceProfile> DeviceProfiles() { return Table(); }

const DeviceProfile& FindDeviceProfile(std::string_view name) {
  for (const DeviceProfile& p : Table()) {
    if (p.name == name) return p;
  }
  std::ostringstream msg;
  msg << "FindDeviceProfile: unknown device profile '" << name << "'; valid names:";
  for (const DeviceProfile& p : Table()) msg << ' ' << p.name;
  throw std::invalid_argument(msg.str());
}

void ValidateDeviceProfile(const DeviceProfile& p, std::string_view context) {
  if (p.name.empty()) throw std::invalid_argument(std::string(context) + ": profile name must not be empty");
  RequirePositive(context, p, "max_force_N", p.max_force_N);
  RequirePositive(context, p, "max_stiffness_N_per_m", p.max_stiffness_N_per_m);
  RequireNonNegative(context, p, "max_damping_N_s_per_m", p.max_damping_N_s_per_m);
  RequirePositive(context, p, "workspace_radius_m", p.workspace_radius_m);
  RequirePositive(context, p, "handle_mass_kg", p.handle_mass_kg);
  RequireNonNegative(context, p, "viscous_friction_N_s_per_m", p.viscous_friction_N_s_per_m);
  RequireNonNegative(context, p, "coulomb_friction_N", p.coulomb_friction_N);
  RequireNonNegative(context, p, "encoder_resolution_m", p.encoder_resolution_m);
  RequirePositive(context, p, "force_rate_limit_N_per_s", p.force_rate_limit_N_per_s);
  if (p.continuous_force_N) {
    RequirePositive(context, p, "continuous_force_N", *p.continuous_force_N);
    if (*p.continuous_force_N > p.max_force_N) {
      Fail(context, p, "continuous_force_N", "<= max_force_N", *p.continuous_force_N);
    }
  }
  if (p.max_torque_N_m) RequirePositive(context, p, "max_torque_N_m", *p.max_torque_N_m);
  if (p.max_angular_stiffness_N_m_per_rad) {
    RequirePositive(context, p, "max_angular_stiffness_N_m_per_rad", *p.max_angular_stiffness_N_m_per_rad);
  }
}

}  // namespace hapnav::haptics
