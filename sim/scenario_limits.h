#pragma once
// The ranges a scenario's numbers must lie in, and where each comes from (docs/scenarios.md
// "Ranges"). A value outside is refused when the file is read, so `check` refuses what `run`
// would: each bound is a property of the simulated world or of the devices it serves, not a
// number picked for the test files.

#include "haptics/tool_shape.h"

namespace hapnav::sim {

/// One tick of the slave world (SlaveWorld::kStepS), s: a run shorter than this has no tick.
inline constexpr double kTickS = 1e-3;

/// Longest run and longest trajectory, s: one hour, the longest trial a study may give
/// (task.max_duration, docs/study.md). A scripted approach is one task of a procedure (the
/// bundled ones last 1–3 s); past an hour a run is a mistake in units (ms typed as s), not a task.
inline constexpr double kMaxRunDurationS = 3600.0;

/// Stiffest mapping slope, N/m: the largest max_stiffness_N_per_m of the simulated master devices
/// (haptics/device_profile.h; the desktop's 1000 N/m). A satellite's slope is what max_normal
/// renders on the device at a single contact; a steeper one no simulated master can display
/// stably (DESIGN §6), and at 1e12 N/m a run writes forces of 1e9 N.
double MaxMappingStiffness_N_per_m();

/// Largest force a mapping may give one satellite, N: the largest max_force_N of the simulated
/// master devices (the premium's 8.5 N). More is saturated by every device.
double MaxSatelliteForce_N();

/// Fastest tool-tip motion of a trajectory, m/s: the tool's radius per tick. Faster, the tool
/// moves more than its own radius between two readings of the contact monitor and the force
/// models, and can pass through a nerve thinner than itself unseen. (1 m/s for the 1 mm tool.)
double MaxToolSpeed_m_per_s(const haptics::ToolShape& tool);

}  // namespace hapnav::sim
