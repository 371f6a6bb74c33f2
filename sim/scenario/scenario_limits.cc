#include "sim/scenario/scenario_limits.h"

#include <algorithm>

#include "haptics/device_profile.h"

namespace hapnav::sim {

double MaxMappingStiffness_N_per_m() {
  double k = 0.0;
  for (const haptics::DeviceProfile& p : haptics::DeviceProfiles()) k = std::max(k, p.max_stiffness_N_per_m);
  return k;
}

double MaxSatelliteForce_N() {
  double f = 0.0;
  for (const haptics::DeviceProfile& p : haptics::DeviceProfiles()) f = std::max(f, p.max_force_N);
  return f;
}

double MaxToolSpeed_m_per_s(const haptics::ToolShape& tool) { return tool.radius_m / kTickS; }

}  // namespace hapnav::sim
