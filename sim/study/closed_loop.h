#pragma once
// The whole closed loop of docs/design.md §2, one trial: virtual operator → master device → teleoperation
// link → slave arm in the Bullet world → the support force model on the untouchable field →
// back through the link, the stabiliser and the device to the operator's hand.
//
// One tick n = 0 … (T = 1 ms, the same period everywhere):
//  1. F_hand = operator.Step(device's true handle position and velocity, the force the device
//     applied over period n − 1) — the operator feels nothing else (sim/teleop/virtual_operator.h);
//  2. link.Step(the device's readings, the slave's force F_W and tool velocity of tick n − 1)
//     → the slave target X_WT* and the force command F_D (sim/teleop/teleop_link.h);
//  3. F_cmd = stabiliser.Update(F_D, device readings) (pass-through by default, the paper's
//     setting); a stabiliser fault faults the device;
//  4. device.Step(F_hand, F_cmd) (haptics/master_device.h: saturation, rate limit, ramp);
//  5. the arm tracks X_WT* (ArmTracker: IK + PD), the tissue moves, SlaveWorld::Step;
//  6. F_W = the support model's force at the tool pose Bullet reports (zero without support),
//     v_WT the tip's mean velocity over the tick;
//  7. the depth d of the tool's real surface in the untouchable region (ToolSurfaceDistance::Depth
//     on the field the model reads) and, with support, the unfelt-contact tally: d > 0 while the
//     model's |F_W| < ½·g(m + δ + d) (haptics/unfelt_contact.h).
// The operator's targets are given in the world and mapped to the device frame through the
// inverse of the link's motion mapping at its anchor: p_D = p_DH_a + R_WDᵀ (p_W − p_W,start)/s.
//
// A trial ends when the operator's path (with its dwells) is done — its elapsed time — or at
// max_duration_s (not completed). Errors are the contact monitor's events between the tool and
// untouchable tissue (colliders carrying an untouchable label), the paper's "errors".
//
// The scenario's clicks (untouchable.clicks) apply as in `hapnav run`: before the first tick, or
// at the start of their tick.
//
// Deterministic: the same scenario, configuration and operator give the same bits.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "haptics/force_model.h"
#include "haptics/force_stabiliser.h"
#include "haptics/master_device.h"
#include "haptics/unfelt_contact.h"
#include "sim/robot/slave_world.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_files.h"
#include "sim/teleop/teleop_link.h"
#include "sim/teleop/virtual_operator.h"

namespace hapnav::sim {

/// The task of one trial, in the world frame W (m).
struct TrialTask {
  haptics::Vec3 start_W = haptics::Vec3::Zero();       ///< where the tool tip starts (at rest)
  std::vector<haptics::Vec3> targets_W;                ///< the points the operator moves the tip to, in order
  double dwell_s = 0.5;                                ///< rest at each target, s
  haptics::Vec3 tool_axis_W = haptics::Vec3::UnitZ();  ///< the tool's axis (tip → shaft), held
  /// Where start_W was given (a study's task.start), for the refusal of a start the arm cannot
  /// reach; without a file, the refusal names the scenario and "the study's task.start".
  InputPlace start_at;

  /// Throws std::invalid_argument "TrialTask: FIELD must be RULE, got VALUE": start and targets
  /// finite, one target at least, dwell finite and ≥ 0, tool axis finite and non-zero.
  void Validate() const;
};

struct ClosedLoopConfig {
  haptics::MasterDeviceConfig device;         ///< the hand's mass is added to the handle (WithHandMass)
  haptics::ForceStabiliserConfig stabiliser;  ///< off by default (the paper's setting)
  TeleopLinkConfig link;                      ///< channels, mapping (motion scale, force scale), passivity
  /// The haptic support: the force model fed to the master; none = no support (zero force).
  std::optional<haptics::ForceModelKind> support;
  double max_duration_s = 120.0;    ///< a trial still running then is stopped (not completed), s
  double reach_tolerance_m = 1e-3;  ///< a target counts as reached when the tip came this close, m
  bool record_ticks = false;        ///< keep the per-tick trace (TrialResult::ticks)
  /// Throws std::invalid_argument "ClosedLoopConfig: FIELD must be RULE, got VALUE": the parts'
  /// own Validate, positive finite duration and tolerance, every period the slave world's step.
  void Validate() const;
};

/// One tick of the trace, when recorded.
struct ClosedLoopTick {
  double t_s = 0.0;
  haptics::Vec3 handle_D = haptics::Vec3::Zero();   ///< true handle position (m, D)
  haptics::Vec3 intent_D = haptics::Vec3::Zero();   ///< the operator's intended position (m, D)
  haptics::Vec3 tip_W = haptics::Vec3::Zero();      ///< tool tip Bullet reports (m, W)
  haptics::Vec3 target_W = haptics::Vec3::Zero();   ///< the link's slave target (m, W)
  haptics::Vec3 force_W = haptics::Vec3::Zero();    ///< support force on the slave side (N, W)
  haptics::Vec3 applied_D = haptics::Vec3::Zero();  ///< the force the device applied (N, D)
  double penetration_m = 0.0;                       ///< deepest penetration into untouchable tissue now
};

struct TrialResult {
  int errors = 0;                           ///< contact onsets with untouchable tissue
  double error_time_s = 0.0;                ///< summed duration of those contacts, s
  double deepest_m = 0.0;                   ///< deepest penetration into untouchable tissue, m
  double elapsed_s = 0.0;                   ///< time to finish the path (or max_duration_s), s
  bool completed = false;                   ///< the operator finished within max_duration_s
  int reached_targets = 0;                  ///< targets the tip came within reach_tolerance_m of
  std::vector<ContactEvent> errors_detail;  ///< the untouchable contacts
  double max_applied_force_N = 0.0;         ///< largest |force| the device applied
  double master_energy_J = 0.0;             ///< the passivity observer's E at the end (J)
  double min_master_energy_J = 0.0;         ///< its minimum over the trial (J)
  std::int64_t device_faults = 0;           ///< times the device faulted (0 in a healthy trial)
  std::int64_t ticks_run = 0;
  /// contact_ticks: the ticks with the tool's surface in the untouchable region, in every trial;
  /// with support, unfelt_ticks and the rest: the support model's unfelt contacts
  /// (haptics/unfelt_contact.h). Without support nothing is owed: they stay 0 and none.
  haptics::UnfeltContactCount unfelt;
  std::vector<ClosedLoopTick> ticks;  ///< when record_ticks
};

/// The targets of `task` in the device frame (see the file comment).
std::vector<haptics::Vec3> TaskTargetsInDevice(const TrialTask& task, const TeleopMappingConfig& mapping);

/// Runs one trial of `operator_params` on `task` in the world of `scenario` (built afresh).
/// Throws std::invalid_argument for an invalid configuration or task (naming the field), and
/// what BuildScenarioWorld and ArmTracker throw.
TrialResult RunClosedLoopTrial(const Scenario& scenario, const ClosedLoopConfig& config,
                               const OperatorTraits& operator_params, const TrialTask& task);
/// The same on the scenario's files `assets` (LoadScenarioAssets), which trials on several threads
/// may share.
TrialResult RunClosedLoopTrial(const Scenario& scenario, std::shared_ptr<const ScenarioAssets> assets,
                               const ClosedLoopConfig& config, const OperatorTraits& operator_params,
                               const TrialTask& task);

}  // namespace hapnav::sim
