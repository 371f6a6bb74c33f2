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
#include "sim/closed_loop.h"
#include "sim/operator_population.h"
#include "sim/scenario.h"

namespace hapnav::sim {

struct StudyTaskSpec {
  TrialTask task;                 ///< start, targets (return_to_start appends the start), dwell, tool axis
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
  Scenario scenario;               ///< as LoadScenario read it
  int operators = 16;              ///< even: two groups of operators / 2 (Table 1)
  std::uint64_t seed = 1;
  bool practice = true;            ///< the practice trials of Table 1 (Proc. 1–2)
  /// The support conditions: each model is a study of its own against the shared no-support trials.
  std::vector<haptics::ForceModelKind> models{haptics::ForceModelKind::kMaxNormal};
  StudyTaskSpec task;
  ClosedLoopConfig loop;           ///< device, stabiliser (off), link; support set per trial
  OperatorPopulation population;
  std::filesystem::path output_dir;
};

/// Reads and checks a study file and the scenario it names. Throws ConfigError
/// "FILE:LINE:COL: KEY: reason".
StudySpec LoadStudy(const std::filesystem::path& file);

}  // namespace hapnav::sim
