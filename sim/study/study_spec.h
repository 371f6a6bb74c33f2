#pragma once
// Study files (YAML): the paper's user study (§4, Tables 1–2) repeated in simulation with virtual
// operators. A study names a scenario for the world (robot, anatomy, untouchable tissue, haptics;
// the scenario's own trajectory is not used), the task (start point, targets on the tumour), the
// operators, the master device, the teleoperation link and the force models to compare as the
// "haptic support". Every key, its unit and default: docs/study.md. SI units (m, s, N).
#include <filesystem>
#include <string>
#include <vector>

#include "haptics/force_model.h"
#include "sim/scenario/scenario.h"
#include "sim/study/closed_loop.h"
#include "sim/teleop/operator_population.h"

namespace hapnav::sim {

struct StudyTaskSpec {
  TrialTask task;  ///< start, targets (return_to_start appends the start), dwell, tool axis
  /// SD of an operator's aim at each target, per axis, per trial (m): where a person means to put
  /// the tool is not exactly the target. Drawn per (operator, trial) from the study's seed.
  double aim_error_m = 0.8e-3;
  /// The aim error is multiplied by this after each trial the operator has done (practice makes
  /// steadier hands: 1 = no learning). Table 1's counterbalanced order cancels it between conditions.
  double learning = 0.9;
};

struct StudySpec {
  std::filesystem::path file;
  std::filesystem::path scenario_file;
  Scenario scenario;   ///< as LoadScenario read it
  int operators = 16;  ///< even: two groups of operators / 2 (Table 1)
  std::uint64_t seed = 1;
  bool practice = true;  ///< the practice trials of Table 1 (Proc. 1–2)
  /// The support conditions: each model is a study of its own against the shared no-support trials.
  std::vector<haptics::ForceModelKind> models{haptics::ForceModelKind::kMaxNormal};
  StudyTaskSpec task;
  ClosedLoopConfig loop;  ///< device, stabiliser (off), link; support set per trial
  OperatorPopulation population;
  std::filesystem::path output_dir;
};

/// The ranges of a study's numbers (docs/study.md "Ranges"), each from the hardware or the people
/// it models; the same bound applies to a command-line flag as to its key.
///  - operators: even, 2 … kMaxOperators (two equal groups, Table 1; 1000 is 60 times the paper's
///    16 and some hours of simulation);
///  - teleop.latency, teleop.jitter: [0, kMaxLatencyS] per direction: ten times the 155 ms round
///    trip of the first transatlantic telesurgery (Marescaux et al., Nature 2001) and beyond what
///    an operator can steer a tool through; 10 s is move-and-wait, not teleoperation;
///  - teleop.loss: [0, kMaxPacketLoss]: at loss p the link still delivers (1 − p) · 1000 updates
///    a second; at p ≤ 0.5 that is at least 500 Hz, the slowest rate at which haptic rendering of
///    stiff contact is conventionally run; at p = 1 nothing reaches the slave at all;
///  - teleop.motion_scale: [kMinMotionScale, kMaxMotionScale]: surgical telemanipulators scale the
///    hand's motion down (1:1 to 1:20); above 1 the slave amplifies the hand's tremor, and 1:100
///    is finer than any of them. The task must also fit the master's workspace at that scale:
///    every target's distance from the start divided by the scale within the device profile's
///    workspace radius.
inline constexpr int kMaxOperators = 1000;
inline constexpr double kMaxLatencyS = 1.0;
inline constexpr double kMaxPacketLoss = 0.5;
inline constexpr double kMinMotionScale = 0.01;
inline constexpr double kMaxMotionScale = 1.0;

/// Why `operators` is not a valid number of operators (empty when it is): even, 2 … kMaxOperators.
std::string OperatorsProblem(int operators);

/// Reads and checks a study file and the scenario it names. Throws ConfigError
/// "FILE:LINE:COL: KEY: reason".
StudySpec LoadStudy(const std::filesystem::path& file);

}  // namespace hapnav::sim
