#include "sim/study/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "haptics/config_check.h"
#include "haptics/tool_surface_distance.h"
#include "sim/scenario/scenario_world.h"

namespace hapnav::sim {
namespace {

using haptics::Vec3;

}  // namespace

void TrialTask::Validate() const {
  constexpr haptics::ConfigCheck Require("TrialTask");
  Require.Finite("start_W", start_W);
  Require(!targets_W.empty(), "targets_W", "non-empty (one target at least)", targets_W.size());
  for (std::size_t i = 0; i < targets_W.size(); ++i) {
    Require.Finite("targets_W[" + std::to_string(i) + "]", targets_W[i]);
  }
  Require.NonNegative("dwell_s", dwell_s);
  Require(tool_axis_W.allFinite() && tool_axis_W.norm() >= 1e-9, "tool_axis_W", "finite and non-zero", tool_axis_W);
}

void ClosedLoopConfig::Validate() const {
  constexpr haptics::ConfigCheck Require("ClosedLoopConfig");
  device.Validate();
  stabiliser.Validate();
  link.Validate();
  Require.Positive("max_duration_s", max_duration_s);
  Require.Positive("reach_tolerance_m", reach_tolerance_m);
  const std::string step = "the slave world's step, " + fmt::format("{}", SlaveWorld::kStepS) + " s";
  Require(device.period_s == SlaveWorld::kStepS, "device.period_s", step, device.period_s);
  Require(stabiliser.period_s == SlaveWorld::kStepS, "stabiliser.period_s", step, stabiliser.period_s);
  Require(link.period_s == SlaveWorld::kStepS, "link.period_s", step, link.period_s);
}

std::vector<Vec3> TaskTargetsInDevice(const TrialTask& task, const TeleopMappingConfig& mapping) {
  std::vector<Vec3> out;
  const Vec3 anchor_D = mapping.X_DH_anchor.translation();
  for (const Vec3& p_W : task.targets_W) {
    out.push_back(anchor_D + mapping.R_WD.transpose() * (p_W - task.start_W) / mapping.motion_scale);
  }
  return out;
}

TrialResult RunClosedLoopTrial(const Scenario& scenario, const ClosedLoopConfig& config,
                               const OperatorTraits& operator_params, const TrialTask& task) {
  return RunClosedLoopTrial(scenario, std::make_shared<const ScenarioAssets>(LoadScenarioAssets(scenario)), config,
                            operator_params, task);
}

TrialResult RunClosedLoopTrial(const Scenario& scenario, std::shared_ptr<const ScenarioAssets> assets,
                               const ClosedLoopConfig& config, const OperatorTraits& operator_params,
                               const TrialTask& task) {
  config.Validate();
  task.Validate();
  operator_params.Validate();

  std::unique_ptr<ScenarioWorld> world = BuildScenarioWorld(scenario, std::move(assets));
  ScenarioWorld& w = *world;
  SlaveWorld& slave = *w.slave;
  const Vec3 axis = task.tool_axis_W.normalized();
  ArmTracker arm(w, task.start_W, axis,
                 task.start_at.file.empty() ? InputPlace{scenario.file, 0, 0, "the study's task.start"} : task.start_at,
                 "task.tool_axis");
  if (w.clicks) w.clicks->ApplyBeforeRun();

  // Master side: the operator's path in D, the device with the hand's mass, the link anchored
  // at the slave's initial tool pose.
  VirtualOperatorConfig oc;
  oc.period_s = config.link.period_s;
  oc.params = operator_params;
  oc.start_D = config.link.mapping.X_DH_anchor.translation();
  for (const Vec3& p_D : TaskTargetsInDevice(task, config.link.mapping)) {
    oc.targets.push_back(PathTarget{p_D, 0.0, task.dwell_s});
  }
  VirtualOperator op(oc);
  haptics::MasterDeviceConfig dc = WithHandMass(config.device, operator_params.hand);
  dc.initial_position_m = oc.start_D;
  haptics::MasterDevice device(dc);
  haptics::ForceStabiliser stabiliser(config.stabiliser);
  TeleopLink link(config.link, ToolTargetPose(task.start_W, axis, arm.SolutionToolPose().linear().col(0)));
  std::optional<haptics::ForceModel> model;
  std::optional<haptics::UnfeltContactRule> unfelt_rule;
  if (config.support) {
    model.emplace(haptics::MakeForceModel(*config.support, ModelConfig(scenario, w)));
    unfelt_rule.emplace(haptics::UnfeltContactRule::For(*model));
  }
  const haptics::ToolSurfaceDistance tool_surface(scenario.tool);

  std::vector<bool> untouchable(static_cast<std::size_t>(slave.tissue_count()));
  for (int id = 0; id < slave.tissue_count(); ++id)
    untouchable[static_cast<std::size_t>(id)] = w.IsUntouchableCollider(id);
  std::vector<double> closest(task.targets_W.size(), std::numeric_limits<double>::infinity());

  TrialResult result;
  const std::int64_t max_ticks = std::llround(config.max_duration_s / config.link.period_s);
  if (config.record_ticks) result.ticks.reserve(static_cast<std::size_t>(std::min<std::int64_t>(max_ticks, 1 << 22)));
  Vec3 force_W = Vec3::Zero(), velocity_W = Vec3::Zero();
  Vec3 tip_prev = slave.ToolPose().translation();
  device.Enable();
  std::int64_t n = 0;
  for (; n < max_ticks && !op.finished(); ++n) {
    const Vec3& hand = op.Step(device.true_position(), device.true_velocity(), device.applied_force());
    const TeleopLinkOutput& out = link.Step(MasterSample::FromDevice(device), SlaveSample{force_W, velocity_W});
    const Vec3& command = stabiliser.Update(out.force_command_D, device.position(), device.velocity());
    const bool was_faulted = device.state() == haptics::DeviceState::kFaulted;
    if (stabiliser.fault()) device.Fault("the stabiliser faulted");
    device.Step(hand, command);
    if (!was_faulted && device.state() == haptics::DeviceState::kFaulted) ++result.device_faults;

    // The clicks of this tick apply inside the slave half: nothing above reads the field.
    StepSlaveTick(w, arm, n + 1, out.X_WT_target.translation(), out.X_WT_target.linear().col(2));
    const double t = static_cast<double>(n + 1) * SlaveWorld::kStepS;
    const Pose X_WT = slave.ToolPose();
    const Vec3 tip = X_WT.translation();
    force_W = model ? model->Evaluate(X_WT, w.field).force_W : Vec3::Zero();
    velocity_W = (tip - tip_prev) / SlaveWorld::kStepS;
    tip_prev = tip;
    const double depth = tool_surface.Depth(X_WT, w.field);
    if (unfelt_rule) {
      result.unfelt.Add(*unfelt_rule, t, depth, force_W.norm());
    } else if (depth > 0.0) {
      ++result.unfelt.contact_ticks;
    }

    for (std::size_t i = 0; i < closest.size(); ++i)
      closest[i] = std::min(closest[i], (tip - task.targets_W[i]).norm());
    result.max_applied_force_N = std::max(result.max_applied_force_N, device.applied_force().norm());
    if (config.record_ticks) {
      double depth = 0.0;
      for (int id = 0; id < slave.tissue_count(); ++id) {
        if (untouchable[static_cast<std::size_t>(id)]) depth = std::max(depth, slave.CurrentPenetration(id));
      }
      result.ticks.push_back(ClosedLoopTick{t, device.true_position(), op.intent_position(), tip,
                                            out.X_WT_target.translation(), force_W, device.applied_force(), depth});
    }
  }
  slave.Finish();
  result.ticks_run = n;
  result.elapsed_s = static_cast<double>(n) * SlaveWorld::kStepS;
  result.completed = op.finished();
  for (double d : closest) result.reached_targets += d <= config.reach_tolerance_m ? 1 : 0;
  for (const ContactEvent& e : slave.contacts()) {
    for (int id = 0; id < slave.tissue_count(); ++id) {
      if (slave.tissue_name(id) == e.tissue && untouchable[static_cast<std::size_t>(id)]) {
        result.errors_detail.push_back(e);
        ++result.errors;
        result.error_time_s += e.end_s - e.start_s;
        result.deepest_m = std::max(result.deepest_m, e.deepest_m);
      }
    }
  }
  result.master_energy_J = link.master_energy_J();
  result.min_master_energy_J = link.min_master_energy_J();
  return result;
}

}  // namespace hapnav::sim
