#pragma once
// Master device profiles (docs/design.md §6): the limits and the physical parameters of the simulated
// PHANToM-class devices.
//
// Where the numbers come from:
//  - max force, continuous force (touch), max torque and angular stiffness (premium15_6dof), max
//    stiffness, max damping and workspace radius: the docs/design.md §6 table (software limits as coded
//    in CHAI3D's device table; datasheet values where known).
//  - handle mass, viscous and Coulomb friction, encoder resolution and force rate limit: NOT in
//    the table. They are plausible PHANToM-class values chosen by hapnav, of the order the
//    manufacturers' spec sheets give (apparent mass at the tip 45–150 g, backdrive friction a few
//    hundredths of a newton, nominal position resolution 0.02–0.06 mm); the physical damping is
//    assumed small (a few mN·s/m, a low-friction cable-driven linkage); the rate limit slews from
//    zero to the max force in 2–4 ms. None of them was measured on a device or checked against a
//    datasheet here; treat them as representative.

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace hapnav::haptics {

/// One device's limits and physics. All SI; forces at the handle (the stylus tip).
struct DeviceProfile {
  std::string name;
  double max_force_N = 0.0;                  ///< peak force, saturation of the commanded force
  std::optional<double> continuous_force_N;  ///< continuous (thermal) force where given; reported, not enforced
  std::optional<double> max_torque_N_m;      ///< 6-DoF force devices only; reported (the simulator renders force)
  double max_stiffness_N_per_m = 0.0;        ///< largest virtual stiffness the vendor recommends
  std::optional<double> max_angular_stiffness_N_m_per_rad;  ///< 6-DoF force devices only
  double max_damping_N_s_per_m = 0.0;                       ///< largest virtual damping the vendor recommends
  double workspace_radius_m = 0.0;                          ///< radius of the usable workspace sphere
  double handle_mass_kg = 0.0;                              ///< apparent mass at the handle
  double viscous_friction_N_s_per_m = 0.0;                  ///< physical damping b of the mechanism
  double coulomb_friction_N = 0.0;                          ///< physical dry friction f_c (static = kinetic)
  double encoder_resolution_m = 0.0;                        ///< Δ, position quantum per axis; 0 is an ideal encoder
  double force_rate_limit_N_per_s = 0.0;                    ///< largest |dF/dt| of the force the motors apply

  /// Checks a (possibly hand-made) profile: max force, max stiffness, workspace radius, handle
  /// mass and rate limit finite and > 0; max damping, friction and encoder resolution finite and
  /// ≥ 0; optional values finite and > 0; continuous force ≤ max force; name not empty. Throws
  /// std::invalid_argument "CONTEXT: profile 'NAME': FIELD must be RULE, got VALUE".
  void Validate(std::string_view context = "DeviceProfile") const;
};

/// The four profiles of docs/design.md §6, in the order touch, omni, desktop, premium15_6dof.
std::span<const DeviceProfile> DeviceProfiles();

/// The profile called `name`. Throws std::invalid_argument naming `name` and listing the valid
/// names when there is none.
const DeviceProfile& FindDeviceProfile(std::string_view name);

}  // namespace hapnav::haptics
