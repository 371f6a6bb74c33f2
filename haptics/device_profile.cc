#include "haptics/device_profile.h"

#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "haptics/config_check.h"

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

void DeviceProfile::Validate(std::string_view context) const {
  RequireField(!name.empty(), context, "profile name", "non-empty", name);
  const std::string owner = std::string(context) + ": profile '" + name + "'";
  const ConfigCheck Require(owner);
  Require.Positive("max_force_N", max_force_N);
  Require.Positive("max_stiffness_N_per_m", max_stiffness_N_per_m);
  Require.NonNegative("max_damping_N_s_per_m", max_damping_N_s_per_m);
  Require.Positive("workspace_radius_m", workspace_radius_m);
  Require.Positive("handle_mass_kg", handle_mass_kg);
  Require.NonNegative("viscous_friction_N_s_per_m", viscous_friction_N_s_per_m);
  Require.NonNegative("coulomb_friction_N", coulomb_friction_N);
  Require.NonNegative("encoder_resolution_m", encoder_resolution_m);
  Require.Positive("force_rate_limit_N_per_s", force_rate_limit_N_per_s);
  if (continuous_force_N) {
    Require.Positive("continuous_force_N", *continuous_force_N);
    Require(*continuous_force_N <= max_force_N, "continuous_force_N", "<= max_force_N", *continuous_force_N);
  }
  if (max_torque_N_m) Require.Positive("max_torque_N_m", *max_torque_N_m);
  if (max_angular_stiffness_N_m_per_rad) {
    Require.Positive("max_angular_stiffness_N_m_per_rad", *max_angular_stiffness_N_m_per_rad);
  }
}

}  // namespace hapnav::haptics
