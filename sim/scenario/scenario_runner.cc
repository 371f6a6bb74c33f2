#include "sim/scenario/scenario_runner.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "haptics/tool_surface_distance.h"
#include "sim/common/memory_budget.h"
#include "sim/scenario/arm_reach.h"
#include "sim/scenario/scenario_clicks.h"
#include "sim/scenario/scenario_world.h"

namespace hapnav::sim {
namespace {

using haptics::ForceModelKind;

std::string Where(const Scenario& s, const char* key) {
  return fmt::format("RunScenario: {}: {}", s.file.string(), key);
}

}  // namespace

void CheckRunTableMemory(const Scenario& s, int joints, int tissues) {
  const double models = static_cast<double>(s.models.empty() ? haptics::AllForceModels().size() : s.models.size());
  const long ticks = RunLengthOf(s).longest;
  const std::string what = fmt::format(
      "the run's table of {} ticks ({:g} s at 1 kHz) x ({} joints, {} tissues, {:g} "
      "force models)",
      ticks, static_cast<double>(ticks) * SlaveWorld::kStepS, joints, tissues, models);
  if (const auto over = OverMemoryBudget(RunTableBytes(static_cast<double>(ticks), joints, tissues, models), what)) {
    throw ConfigError(s.duration_at, *over + "; a shorter run.duration, fewer models or fewer tissues need less");
  }
}

namespace {

// The run of both RunScenario forms: `sink` (may be null) receives every tick; `hold` keeps them in
// RunOutput::ticks and ModelRun::results.
RunOutput RunTicks(const Scenario& s, TickSink* sink, bool hold, const std::function<void(double)>& progress) {
  const TrajectorySpec& traj = s.trajectory;
  if (traj.kind == TrajectoryKind::kApproach && traj.points_W.size() != 2) {
    throw std::invalid_argument(Where(s, "trajectory") + ": an approach needs `from` and `to`");
  }
  if (traj.kind == TrajectoryKind::kWaypoints &&
      (traj.points_W.empty() || traj.points_W.size() != traj.times_s.size())) {
    throw std::invalid_argument(Where(s, "trajectory.points") + ": needs timed points");
  }

  RunOutput out;
  out.scenario_name = s.file.stem().string();
  std::unique_ptr<ScenarioWorld> world = BuildScenarioWorld(s);
  ScenarioWorld& w = *world;
  SlaveWorld& slave = *w.slave;
  for (std::size_t j = 0; j < w.model.joints.size(); ++j) {
    out.joint_names.push_back(w.model.joints[j].name);
    if (w.model.joints[j].type != RobotJoint::kFixed) out.movable_joints.push_back(static_cast<int>(j));
  }
  for (int id = 0; id < slave.tissue_count(); ++id) out.tissue_names.push_back(slave.tissue_name(id));
  if (hold) CheckRunTableMemory(s, static_cast<int>(w.model.joints.size()), slave.tissue_count());

  // Force models and the tool-surface distance. An empty list means all eight (Scenario::models).
  std::vector<haptics::ForceModel> models;
  const std::vector<ForceModelKind> kinds =
      s.models.empty() ? std::vector<ForceModelKind>(haptics::AllForceModels().begin(), haptics::AllForceModels().end())
                       : s.models;
  // Models that read the same satellites (haptics::SameReadings) are evaluated once per tick:
  // reads_from[i] is the earlier model whose readings model i rescales, or i itself.
  std::vector<std::size_t> reads_from;
  const haptics::HapticsConfig model_config = ModelConfig(s, w);
  for (ForceModelKind kind : kinds) {
    std::size_t from = models.size();
    for (std::size_t j = 0; j < models.size(); ++j) {
      if (reads_from[j] == j && haptics::SameReadings(kinds[j], kind)) {
        from = j;
        break;
      }
    }
    reads_from.push_back(from);
    models.push_back(haptics::MakeForceModel(kind, model_config));
    out.models.push_back(ModelRun{kind, {}, 0, {}, {}});
  }
  // What summary.json needs of each model, tick by tick: its metrics and its unfelt contacts.
  std::vector<haptics::RunMetricsAccumulator> metrics(models.size(), haptics::RunMetricsAccumulator(w.reach_m));
  std::vector<haptics::UnfeltContactRule> unfelt_rules;
  for (const haptics::ForceModel& m : models) unfelt_rules.push_back(haptics::UnfeltContactRule::For(m));
  const haptics::ToolSurfaceDistance tool_distance(s.tool);
  // A continuous_aura model on the same tool has found the tool-surface minimum whenever an object
  // is within its reach: the tool distance is then read from it (the same value, to the bit).
  std::optional<std::size_t> surface_minimum_from;
  for (std::size_t i = 0; i < kinds.size() && !surface_minimum_from; ++i) {
    if (kinds[i] == ForceModelKind::kContinuousAura && model_config.tool.kind == s.tool.kind &&
        model_config.tool.radius_m == s.tool.radius_m && model_config.tool.length_m == s.tool.length_m)
      surface_minimum_from = i;
  }

  const Vec3& axis = traj.tool_axis_W;
  const InputPlace first_at = traj.point_at.empty() ? traj.at : traj.point_at.front();
  ArmTracker arm(w, TrajectoryTarget(traj, 0.0), axis, first_at);
  if (w.clicks) w.clicks->ApplyBeforeRun();

  // Ticks: run.duration; or the trajectory, then the hold until settled, at most run.max_hold.
  const double end_s = TrajectoryEnd(traj);
  const RunLength run_ticks = RunLengthOf(s);
  const long end_tick = run_ticks.end_tick;
  const long window_ticks = run_ticks.settle_window_ticks;
  const bool until_settled = run_ticks.until_settled;
  const long n_max = run_ticks.longest;
  const Vec3 last_W = traj.points_W.back();
  const long progress_every = std::max(1L, n_max / 100);
  if (hold) {
    out.ticks.reserve(static_cast<std::size_t>(n_max));
    for (ModelRun& m : out.models) m.results.reserve(static_cast<std::size_t>(n_max));
  }
  out.tracking.tolerance_m = s.tracking_tolerance_m;
  out.hold.until_settled = until_settled;
  out.hold.trajectory_end_s = end_s;
  out.hold.max_hold_s = s.max_hold_s;
  out.hold.settle_tolerance_m = s.settle_tolerance_m;

  if (sink) sink->Begin(out);

  double sum_sq = 0.0;
  long in_band = 0;  // consecutive ticks, up to this one, with the tip within settle tolerance of the last waypoint
  long n = 0;
  long ik_missed_tick = 0;          // the tick of the first IK miss (0: none)
  std::vector<double> ik_missed_q;  // the joint positions Bullet reports at that tick
  Vec3 final_tip_W = Vec3::Zero();  // the last tick's tip
  // One record and one result per model, overwritten every tick (a streamed run allocates nothing
  // per tick here).
  TickRecord rec;
  rec.penetration_m.resize(static_cast<std::size_t>(slave.tissue_count()));
  std::vector<haptics::ForceResult> results(models.size());
  for (long k = 1; k <= n_max; ++k) {
    const double t = static_cast<double>(k) * SlaveWorld::kStepS;
    const Vec3 target = TrajectoryTarget(traj, t);
    const double ik_error_m = StepSlaveTick(w, arm, k, target, axis);
    if (ik_error_m > s.tracking_tolerance_m && !out.tracking.ik_missed) {
      out.tracking.ik_missed = true;
      out.tracking.ik_missed_at_s = t;
      out.tracking.ik_missed_target_W = target;
      ik_missed_tick = k;
    }

    const Pose X_WT = slave.ToolPose();
    rec.t_s = slave.time_s();
    slave.robot().JointPositions(&rec.q);
    rec.target_W = target;
    rec.tip_W = X_WT.translation();
    rec.R_WT = X_WT.linear();
    rec.tracking_error_m = (rec.tip_W - target).norm();
    for (std::size_t i = 0; i < models.size(); ++i) {
      results[i] =
          reads_from[i] == i ? models[i].Evaluate(X_WT, w.field) : models[i].FromReadings(results[reads_from[i]]);
    }
    const std::optional<double> surface_minimum =
        surface_minimum_from ? models[*surface_minimum_from].last_surface_minimum_m() : std::nullopt;
    rec.tool_distance_m = surface_minimum ? *surface_minimum : tool_distance(X_WT, w.field);
    for (int id = 0; id < slave.tissue_count(); ++id)
      rec.penetration_m[static_cast<std::size_t>(id)] = slave.CurrentPenetration(id);
    if (k == ik_missed_tick) ik_missed_q = rec.q;
    const double depth_m = std::max(0.0, -rec.tool_distance_m);
    haptics::RunSample sample;
    sample.t_s = rec.t_s;
    // With pulsating tissue the step is the tool's motion relative to the tissue it feels.
    sample.p_WTo = rec.tip_W - w.PulseOffset(rec.t_s);
    sample.R_WT = rec.R_WT;
    sample.tool_distance_m = rec.tool_distance_m;
    for (std::size_t i = 0; i < models.size(); ++i) {
      sample.force_W = results[i].force_W;
      metrics[i].Add(sample);
      out.models[i].max_contacts = std::max(out.models[i].max_contacts, results[i].contacts);
      out.models[i].unfelt.Add(unfelt_rules[i], rec.t_s, depth_m, results[i].force_W.norm());
    }
    if (rec.tracking_error_m > out.tracking.max_m) {
      out.tracking.max_m = rec.tracking_error_m;
      out.tracking.max_at_s = rec.t_s;
      out.tracking.max_target_W = target;
    }
    if (rec.tracking_error_m > s.tracking_tolerance_m && out.tracking.ticks_beyond++ == 0) {
      out.tracking.first_beyond_s = rec.t_s;
    }
    sum_sq += rec.tracking_error_m * rec.tracking_error_m;
    in_band = (rec.tip_W - last_W).norm() <= s.settle_tolerance_m ? in_band + 1 : 0;
    final_tip_W = rec.tip_W;
    if (sink) sink->Tick(rec, results);
    if (hold) {
      out.ticks.push_back(rec);
      for (std::size_t i = 0; i < models.size(); ++i) out.models[i].results.push_back(results[i]);
    }
    n = k;
    const bool settled = k >= end_tick && in_band >= window_ticks;
    if (until_settled && settled) break;
    if (progress && (k % progress_every == 0)) progress(static_cast<double>(k) / static_cast<double>(n_max));
  }
  if (progress) progress(1.0);
  slave.Finish();
  out.contacts = slave.contacts();
  out.tracking.followed = out.tracking.ticks_beyond == 0;
  out.hold.hold_s = std::max(0.0, static_cast<double>(n - end_tick) * SlaveWorld::kStepS);
  out.hold.settled = n >= end_tick && in_band >= window_ticks;
  out.hold.settled_after_s =
      out.hold.settled ? std::max(0.0, static_cast<double>(n - in_band - end_tick) * SlaveWorld::kStepS) : 0.0;
  out.hold.final_distance_m = (final_tip_W - last_W).norm();
  if (!out.tracking.followed) {
    // Why: the first target out of reach, or a lag behind reachable targets.
    out.tracking.cause =
        "the arm reaches its targets, but lagged behind a trajectory too fast or too sharp for its "
        "joint loops: slow it down";
    if (out.tracking.ik_missed) {
      const TrackingStats& tr = out.tracking;
      const SlaveWorldConfig& c = slave.config();
      const ReachResult reach =
          ReachTarget(ArmGeometry{&w.model, w.tool_link, c.X_LT, c.X_WB}, tr.ik_missed_target_W, axis, &ik_missed_q);
      if (!reach.reached) {
        out.tracking.cause = fmt::format("from {:.3f} s {}", tr.ik_missed_at_s,
                                         UnreachableReason("", tr.ik_missed_target_W, axis, reach));
      }
    }
  }
  out.tick_count = n;
  out.tracking.rms_m = std::sqrt(sum_sq / static_cast<double>(n));
  out.duration_s = slave.time_s();
  out.untouchable_lipschitz = w.field.lipschitz_bound();
  out.untouchable_smoothing_passes = s.field_smoothing_passes;
  if (w.clicks) out.clicks = w.clicks->Finish();

  for (std::size_t i = 0; i < models.size(); ++i) out.models[i].metrics = metrics[i].metrics();
  return out;
}

}  // namespace

RunOutput RunScenario(const Scenario& s, const std::function<void(double)>& progress) {
  return RunTicks(s, nullptr, true, progress);
}

RunOutput RunScenario(const Scenario& s, TickSink& sink, const std::function<void(double)>& progress) {
  return RunTicks(s, &sink, false, progress);
}

}  // namespace hapnav::sim
