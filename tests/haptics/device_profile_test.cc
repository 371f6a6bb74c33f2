#include "haptics/device_profile.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "haptics/passivity_bounds.h"

namespace hapnav::haptics {
namespace {

TEST(DeviceProfile, TheFourProfilesCarryTheDesignTable) {
  // docs/design.md §6, literally.
  ASSERT_EQ(DeviceProfiles().size(), 4u);
  const DeviceProfile& touch = FindDeviceProfile("touch");
  EXPECT_EQ(touch.max_force_N, 3.3);
  EXPECT_EQ(touch.continuous_force_N, 0.88);
  EXPECT_EQ(touch.max_stiffness_N_per_m, 400.0);
  EXPECT_EQ(touch.max_damping_N_s_per_m, 4.0);
  EXPECT_EQ(touch.workspace_radius_m, 0.075);

  const DeviceProfile& omni = FindDeviceProfile("omni");
  EXPECT_EQ(omni.max_force_N, 3.3);
  EXPECT_EQ(omni.max_stiffness_N_per_m, 700.0);
  EXPECT_EQ(omni.max_damping_N_s_per_m, 5.0);
  EXPECT_EQ(omni.workspace_radius_m, 0.10);

  const DeviceProfile& desktop = FindDeviceProfile("desktop");
  EXPECT_EQ(desktop.max_force_N, 7.9);
  EXPECT_EQ(desktop.max_stiffness_N_per_m, 1000.0);
  EXPECT_EQ(desktop.max_damping_N_s_per_m, 5.0);
  EXPECT_EQ(desktop.workspace_radius_m, 0.10);

  const DeviceProfile& premium = FindDeviceProfile("premium15_6dof");
  EXPECT_EQ(premium.max_force_N, 8.5);
  EXPECT_EQ(premium.max_torque_N_m, 0.188);
  EXPECT_EQ(premium.max_stiffness_N_per_m, 800.0);
  EXPECT_EQ(premium.max_angular_stiffness_N_m_per_rad, 0.3);
  EXPECT_EQ(premium.max_damping_N_s_per_m, 5.0);
  EXPECT_EQ(premium.workspace_radius_m, 0.12);

  // Only the 6-DoF force device has torque figures; only touch a continuous force in the table.
  EXPECT_FALSE(touch.max_torque_N_m);
  EXPECT_FALSE(omni.continuous_force_N);
}

TEST(DeviceProfile, EveryProfileValidates) {
  for (const DeviceProfile& p : DeviceProfiles()) EXPECT_NO_THROW(p.Validate()) << p.name;
}

TEST(DeviceProfile, PlausibleValuesAgreeWithTheTable) {
  for (const DeviceProfile& p : DeviceProfiles()) {
    // Friction and encoder were chosen so that the Abbott–Okamura quantisation bound 2f_c/Δ does
    // not undercut the vendor's recommended stiffness: the table's limit stays the binding one.
    EXPECT_GT(QuantisationStiffnessLimit(p.coulomb_friction_N, p.encoder_resolution_m), p.max_stiffness_N_per_m)
        << p.name;
    // The rate limit slews from zero to the max force in 2–4 ms (the header's stated choice).
    const double slew_s = p.max_force_N / p.force_rate_limit_N_per_s;
    EXPECT_GE(slew_s, 2e-3) << p.name;
    EXPECT_LE(slew_s, 4e-3) << p.name;
    // Apparent mass 45–150 g, friction below a tenth of a newton, resolution 0.02–0.06 mm.
    EXPECT_GE(p.handle_mass_kg, 0.045);
    EXPECT_LE(p.handle_mass_kg, 0.150);
    EXPECT_LT(p.coulomb_friction_N, 0.1);
    EXPECT_GE(p.encoder_resolution_m, 0.02e-3);
    EXPECT_LE(p.encoder_resolution_m, 0.06e-3);
  }
}

TEST(DeviceProfile, UnknownNameListsTheValidOnes) {
  try {
    FindDeviceProfile("falcon");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("falcon"), std::string::npos) << what;
    for (const DeviceProfile& p : DeviceProfiles()) EXPECT_NE(what.find(p.name), std::string::npos) << what;
  }
}

TEST(DeviceProfile, ValidateNamesTheBadField) {
  auto expect_field = [](DeviceProfile p, const std::string& field) {
    try {
      p.Validate("test");
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  const DeviceProfile touch = FindDeviceProfile("touch");
  DeviceProfile p = touch;
  p.max_force_N = 0.0;
  expect_field(p, "max_force_N");
  p = touch;
  p.encoder_resolution_m = -1e-5;
  expect_field(p, "encoder_resolution_m");
  p = touch;
  p.handle_mass_kg = std::numeric_limits<double>::quiet_NaN();
  expect_field(p, "handle_mass_kg");
  p = touch;
  p.continuous_force_N = 5.0;  // above the 3.3 N peak
  expect_field(p, "continuous_force_N");
  p = touch;
  p.force_rate_limit_N_per_s = 0.0;
  expect_field(p, "force_rate_limit_N_per_s");
  p = touch;
  p.name.clear();
  expect_field(p, "name");
  // An ideal encoder and a frictionless mechanism are valid values, not sentinels.
  p = touch;
  p.encoder_resolution_m = 0.0;
  p.coulomb_friction_N = 0.0;
  EXPECT_NO_THROW(p.Validate());
}

}  // namespace
}  // namespace hapnav::haptics
