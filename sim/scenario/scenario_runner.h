#pragma once
// Runs a scenario file in the Bullet world (docs/design.md §2 "one tick"): the slave arm follows the
// scenario's tool trajectory through inverse kinematics and joint PD control, and every selected
// force model reads the untouchable field at the tool pose Bullet reports, tick by tick at 1 kHz.
// Behind `hapnav run` and `hapnav compare`; written out by sim/scenario/run_report.h.
//
// The world comes from BuildScenarioWorld (sim/scenario/scenario_world.h: robot, colliders, untouchable
// field, tissue motion); the arm follows the targets through its ArmTracker.
// Clicks (untouchable.camera, untouchable.clicks): the camera's view at time 0 linked to the
// volume's objects, an unmarked field for every clicked object not yet marked, the clicks
// without `t` applied before tick 1 and the timed ones at the start of their tick
// (sim/scenario/scenario_clicks.h); RunOutput::clicks says what each did.
//
// One tick k = 1 … N (h = 1 ms, world time t_k = k h after the step):
//   target tip p*(t_k) (approach: constant speed from `from` to `to`, then hold; waypoints:
//   linear interpolation in time, held before the first and after the last) → target pose with
//   z = trajectory.tool_axis and x = the previous solution's tool x projected onto the plane ⟂ z
//   (the tool is axisymmetric, so its roll is free; this keeps the roll continuous) → SolveIk
//   from the previous solution → joint targets q* = q_ik + (2/ω) q̇_ik (the velocity
//   feed-forward that makes the PD law τ = kp(q* − q) − kd q̇ equal kp(q_ik − q) + kd(q̇_ik − q̇),
//   since kd/kp = 2/ω; q̇_ik by the backward difference of the IK solutions) → tissue poses
//   at t_k → SlaveWorld::Step → X_WT = ToolPose() → every model's Evaluate on the untouchable
//   field → record.
// N: run.duration / h; or, with run.duration 0, the trajectory's ticks and then the hold at its
// last waypoint, ended after the first tick k ≥ its end at which the tip has been within
// run.settle_tolerance of that waypoint for the last kSettleWindowS (sim/scenario/scenario_limits.h), or
// after run.max_hold. Every tick's |tip − target| is held against run.tracking_tolerance
// (TrackingStats; a tick whose IK misses its target by more marks the target out of reach).
// Every model's metrics (haptics/stability_metrics.h RunMetricsAccumulator), its most satellites
// in contact and its unfelt contacts (haptics/unfelt_contact.h: the tool's surface in the region
// by the tick's tool_distance, the model's force below half of what its mapping owes at that
// depth) are counted tick by tick, as are the tracking and hold statistics.
//
// What is held. Streamed (RunScenario with a TickSink, behind `hapnav run` and `compare`): each
// tick's record goes to the sink — sim/scenario/ticks_csv.h TicksCsvWriter writes it as a ticks.csv row
// into the command's staging directory — and is dropped; the run holds only the running
// statistics above (a few kB whatever its length: the previous sample per model, the joint
// positions at the first IK miss) and the contact events (one per contact, sim/robot/slave_world.h), so
// its memory does not grow with run.duration. Held (RunScenario without a sink, for programs and
// tests that read the ticks): RunOutput::ticks and ModelRun::results keep every tick, refused past
// the memory budget by CheckRunTableMemory.
// (ArmTracker: IK, velocity feed-forward, critically damped PD; initial posture by IK from the
// home postures.)
//
// Deterministic: no clocks, threads or unordered containers; the same scenario gives the same
// bits (Bullet steps exactly once per tick, sim/robot/slave_world.h).

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "haptics/force_model.h"
#include "haptics/stability_metrics.h"
#include "haptics/unfelt_contact.h"
#include "sim/robot/slave_world.h"
#include "sim/scenario/run_timing.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_clicks.h"
#include "sim/scenario/scenario_world.h"

namespace hapnav::sim {

/// One tick of a run.
struct TickRecord {
  double t_s = 0.0;                                ///< world time after the step, s
  std::vector<double> q;                           ///< joint positions from Bullet, one per RobotModel joint
  haptics::Vec3 target_W = haptics::Vec3::Zero();  ///< trajectory tip target, m
  haptics::Vec3 tip_W = haptics::Vec3::Zero();     ///< the tool tip Bullet reports, m
  haptics::Mat3 R_WT = haptics::Mat3::Identity();  ///< the tool orientation Bullet reports
  double tracking_error_m = 0.0;                   ///< |tip − target|, m
  double tool_distance_m = 0.0;                    ///< exact tool-surface distance to the untouchable region, m
  std::vector<double> penetration_m;               ///< contact monitor, per tissue collider (SlaveWorld ids), m
};

/// One force model over the run.
struct ModelRun {
  haptics::ForceModelKind kind = haptics::ForceModelKind::kMaxNormal;
  /// One per tick, same order as RunOutput::ticks; empty when the run was streamed.
  std::vector<haptics::ForceResult> results;
  int max_contacts = 0;  ///< the most satellites in contact at one tick
  /// docs/design.md §7 jump, jitter, onset, peak; the step length counts the motion of the satellites
  /// (ComputeRunMetrics with reach = the layout's farthest satellite from the tip), relative to
  /// the pulsating tissue when there is one (its pure translation taken out of the tip's path).
  haptics::RunMetrics metrics;
  /// The ticks with the tool's surface in the untouchable region (TickRecord::tool_distance_m < 0,
  /// depth d = −tool_distance_m) and, of those, the ones where this model's |F| was below half
  /// of g(m + δ + d) (haptics/unfelt_contact.h).
  haptics::UnfeltContactCount unfelt;
};

/// How closely the tool tip followed its targets (TickRecord::tracking_error_m), over every tick.
struct TrackingStats {
  double max_m = 0.0;                                  ///< max over ticks of |tip − target|, m
  double rms_m = 0.0;                                  ///< root mean square over ticks, m
  double tolerance_m = 0.0;                            ///< run.tracking_tolerance, m
  bool followed = true;                                ///< max_m ≤ tolerance_m
  long ticks_beyond = 0;                               ///< ticks with |tip − target| > tolerance_m
  double first_beyond_s = 0.0;                         ///< the first of them (0 when none), s
  double max_at_s = 0.0;                               ///< the tick of max_m, s
  haptics::Vec3 max_target_W = haptics::Vec3::Zero();  ///< its target, m
  /// The first tick whose inverse kinematics missed its target by more than tolerance_m (the
  /// target is out of the arm's reach from where it is), and that target; none when ik_missed is false.
  bool ik_missed = false;
  double ik_missed_at_s = 0.0;
  haptics::Vec3 ik_missed_target_W = haptics::Vec3::Zero();
  /// Not followed: why. With an IK miss, what sim/scenario/arm_reach.h ReachTarget says of that target
  /// (from the arm's posture then, and from the home postures); else that the arm reaches its
  /// targets and lagged behind a trajectory too fast or too sharp for its joint loops. Empty when
  /// followed.
  std::string cause;
};

/// The hold after the trajectory ends (sim/scenario/scenario_limits.h run.settle_tolerance, run.max_hold).
struct HoldStats {
  bool until_settled = true;        ///< run.duration 0: the run held until settled, at most max_hold_s
  double trajectory_end_s = 0.0;    ///< when the trajectory ends, s
  double hold_s = 0.0;              ///< simulated time after it (0 when the run ends earlier), s
  double max_hold_s = 0.0;          ///< run.max_hold, s
  double settle_tolerance_m = 0.0;  ///< run.settle_tolerance, m
  /// The tip stayed within settle_tolerance_m of the last waypoint over the run's last
  /// kSettleWindowS (and the trajectory had ended by then).
  bool settled = false;
  /// Settled: the time of the last tick outside the band, after the trajectory's end (0 when the
  /// tip was inside it at the end), s; the hold ran kSettleWindowS past it.
  double settled_after_s = 0.0;
  double final_distance_m = 0.0;  ///< |tip − last waypoint| at the last tick, m
};

struct RunOutput {
  std::string scenario_name;              ///< the scenario file's stem
  std::vector<std::string> joint_names;   ///< RobotModel joint order (TickRecord::q)
  std::vector<int> movable_joints;        ///< indices of the non-fixed joints, ascending
  std::vector<std::string> tissue_names;  ///< collider order (TickRecord::penetration_m)
  long tick_count = 0;                    ///< ticks run
  std::vector<TickRecord> ticks;          ///< every tick when held; empty when streamed (TickSink)
  std::vector<ModelRun> models;           ///< Scenario::models order (all eight when it is empty)
  std::vector<ContactEvent> contacts;     ///< the contact monitor's events, in opening order
  TrackingStats tracking;
  HoldStats hold;
  double duration_s = 0.0;  ///< simulated time, s
  /// Lipschitz bound of the untouchable field (DistanceField::lipschitz_bound): how much steeper
  /// than an exact distance its voxel interpolation may be; the force models' culling uses it.
  double untouchable_lipschitz = 1.0;
  int untouchable_smoothing_passes = 0;  ///< the scenario's haptics.field_smoothing
  /// The clicks of untouchable.clicks in the order applied (sim/scenario/scenario_clicks.h).
  std::vector<ClickRecord> clicks;
};

/// Receives a streamed run's ticks as they are made (RunScenario with a sink).
class TickSink {
 public:
  virtual ~TickSink() = default;
  /// Once, after the world is built and the arm placed at the first target, before tick 1:
  /// `run` has scenario_name, joint_names, movable_joints, tissue_names and every models[].kind
  /// (what ticks.csv's header needs); its statistics are not yet filled. An exception thrown here
  /// ends the run.
  virtual void Begin(const RunOutput& run) = 0;
  /// Each tick in order: its record and one ForceResult per model (RunOutput::models order). Both
  /// are overwritten by the next tick.
  virtual void Tick(const TickRecord& tick, std::span<const haptics::ForceResult> results) = 0;
};

/// Runs `scenario` (as LoadScenario returns it), holding every tick (RunOutput::ticks,
/// ModelRun::results; refused past the memory budget by CheckRunTableMemory). Duration: run.duration; when it is 0, the
/// trajectory's end and then a hold at the last waypoint until the tip has stayed within
/// run.settle_tolerance of it for kSettleWindowS (sim/scenario/scenario_limits.h), at most run.max_hold. `progress`,
/// when set, is called with the fraction done (0 < f ≤ 1) about every 1 % of the ticks and with 1 at the end; holding
/// until settled, the fraction is of the most ticks the run may take (the trajectory and run.max_hold), so it may
/// jump to 1. Throws ConfigError (bad input, sim/common/input_error.h) at the scenario key for what the world cannot
/// be built from (sim/scenario/scenario_files.h: a file that fails to load, a name that matches nothing) and at the
/// first waypoint (trajectory.from or trajectory.points[0].tip) when the arm cannot reach it
/// (sim/scenario/arm_reach.h: IK does not converge; the reason says why), and std::invalid_argument for a Scenario
/// that LoadScenario would not have returned (run.rate not 1000 Hz, a degenerate trajectory).
RunOutput RunScenario(const Scenario& scenario, const std::function<void(double fraction)>& progress = {});

/// The same run streamed: every tick goes to `sink` and is not kept (RunOutput::ticks and
/// ModelRun::results stay empty; every other field is as above, to the bit). Holds no per-tick
/// table, so no run.duration within its range is refused for memory.
RunOutput RunScenario(const Scenario& scenario, TickSink& sink,
                      const std::function<void(double fraction)>& progress = {});

/// Refuses a held run (RunScenario without a sink) whose per-tick table would exceed the memory
/// budget (sim/common/memory_budget.h RunTableBytes with `joints` joint positions, `tissues` colliders
/// and the scenario's models per tick): ConfigError at run.duration (or the trajectory that sets
/// the length) with the estimate. A streamed run (`hapnav run`, `compare`, and so `check`) holds
/// no such table and is not refused for its length.
void CheckRunTableMemory(const Scenario& scenario, int joints, int tissues);

}  // namespace hapnav::sim
