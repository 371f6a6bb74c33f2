#pragma once
// The ranges a scenario's numbers must lie in, and where each comes from (docs/scenarios.md
// "Ranges"). A value outside is refused when the file is read, so `check` refuses what `run`
// would: each bound is a property of the simulated world or of the devices it serves, not a
// number picked for the test files.

#include "haptics/tool_shape.h"

namespace hapnav::sim {

/// One tick of the slave world (SlaveWorld::kStepS), s: a run shorter than this has no tick.
inline constexpr double kTickS = 1e-3;

/// The tool's radius, m: from a 0.1 mm microsurgical needle (radius 0.05 mm) to 10 mm, above the
/// 6 mm of the largest laparoscopic instruments (12 mm trocars). The aura, its satellites and the
/// point shell are sized from it; past 10 mm the number is a unit mistake (mm typed as m).
inline constexpr double kMinToolRadiusM = 0.05e-3;
inline constexpr double kMaxToolRadiusM = 10e-3;
/// The tool's length, m: from a 1 mm tip to 0.5 m, longer than any laparoscopic shaft (0.45 m).
inline constexpr double kMinToolLengthM = 1e-3;
inline constexpr double kMaxToolLengthM = 0.5;

/// Longest run and longest trajectory, s: one hour, the longest trial a study may give
/// (task.max_duration, docs/study.md). A scripted approach is one task of a procedure (the
/// bundled ones last 1–3 s); past an hour a run is a mistake in units (ms typed as s), not a task.
inline constexpr double kMaxRunDurationS = 3600.0;

/// Stiffest mapping slope, N/m: the largest max_stiffness_N_per_m of the simulated master devices
/// (haptics/device_profile.h; the desktop's 1000 N/m). A satellite's slope is what max_normal
/// renders on the device at a single contact; a steeper one no simulated master can display
/// stably (docs/design.md §6), and at 1e12 N/m a run writes forces of 1e9 N.
double MaxMappingStiffness_N_per_m();

/// Largest force a mapping may give one satellite, N: the largest max_force_N of the simulated
/// master devices (the premium's 8.5 N). More is saturated by every device.
double MaxSatelliteForce_N();

/// Fastest tool-tip motion of a trajectory, m/s: the tool's radius per tick. Faster, the tool
/// moves more than its own radius between two readings of the contact monitor and the force
/// models, and can pass through a nerve thinner than itself unseen. (1 m/s for the 1 mm tool.)
double MaxToolSpeed_m_per_s(const haptics::ToolShape& tool);

/// Following the trajectory (run.tracking_tolerance), m: a run whose tool tip strays farther than
/// this from its target at any tick did not follow its trajectory (a warning; `--strict` exits 3).
/// Default 1 mm, the default tool's radius and half its 2 mm aura: within it the tool still covers
/// the axis of its planned path, and the satellites' stand-off still says where contact begins to
/// within half the aura. The bundled trajectories stay within 0.25 mm. Range [1 µm, 10 mm]: 1 µm is
/// how still the arm holds at rest (the joint loops hold the tip to about 1 µm; IK converges to
/// 0.1 µm); 10 mm is the size of the anatomy a scenario is about (the cerebellopontine angle's
/// nerves lie 3–10 mm apart): a tip farther off is among other structures, not on its path.
inline constexpr double kDefaultTrackingToleranceM = 1e-3;
inline constexpr double kMinTrackingToleranceM = 1e-6;
inline constexpr double kMaxTrackingToleranceM = 10e-3;

/// Settling after the trajectory ends (run.settle_tolerance), m: with run.duration 0 the arm holds
/// the last waypoint until its tip has stayed within this distance of it for kSettleWindowS.
/// Default 10 µm: at the paper's 350 N/m that moves a satellite's force by 3.5 mN, a third of the
/// 0.01 N onset threshold (docs/design.md §7), so the last ticks read the forces of the last waypoint.
/// Range [1 µm, run.tracking_tolerance] (1 µm as above).
inline constexpr double kDefaultSettleToleranceM = 10e-6;

/// How long the tip must stay within the settle tolerance to count as settled, s: 1.5 time
/// constants of the joint loops (1/ω = 33 ms, sim/scenario/scenario_world.h), long enough for an arm still
/// moving through the band to leave it.
inline constexpr double kSettleWindowS = 0.05;

/// The longest hold after the trajectory ends (run.max_hold), s. Default 1 s, 30 time constants
/// of the joint loops: the bundled arm settles within 0.25 s, and an arm not settled after 1 s is
/// held off its target (a joint limit, an unreachable last waypoint). Range [0, 10] s: 0 ends the
/// run with the trajectory; 10 s is 300 time constants.
inline constexpr double kDefaultMaxHoldS = 1.0;
inline constexpr double kMaxHoldS = 10.0;

}  // namespace hapnav::sim
