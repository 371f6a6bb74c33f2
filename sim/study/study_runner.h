#pragma once
// Runs a study (sim/study/study_spec.h): the paper's Table 1 protocol for every operator, in closed loop
// (sim/study/closed_loop.h), on several threads.
//
// Table 1. Operators 0 … N/2 − 1 form group 1, the rest group 2. Procedures, in order:
//            group 1                        group 2
//   Proc. 1  practice without support       practice with support
//   Proc. 2  practice with support          practice without support
//   Proc. 3  task without support           task with support
//   Proc. 4  task with support              task without support
// (Proc. 1–2 only when the study has practice.) With several support models, each model's
// with-support trials are run at the same procedure; the without-support trials are shared by all
// models (a model is a study of its own against the same no-support trials).
//
// Per trial: the operator (OperatorPopulation::Draw(seed, i)) aims at each target with an error
// drawn per axis from N(0, (aim_error · learning^k)²), k the procedure's index (0-based: the trials
// the operator has done before), from the stream DeriveSeed(DeriveSeed(seed, i), k). So a trial's
// draws depend only on (seed, operator, procedure), never on the thread that runs it.
//
// Deterministic: the same study file gives the same results whatever the number of threads.
#include <functional>
#include <optional>
#include <vector>

#include "haptics/force_model.h"
#include "sim/study/closed_loop.h"
#include "sim/study/study_spec.h"

namespace hapnav::sim {

enum class StudyPhase { kPractice, kTask };

struct StudyTrial {
  int operator_index = 0;
  int group = 1;      ///< 1 or 2 (Table 1)
  int procedure = 1;  ///< Proc. 1–4 (1–2 without practice: the task trials)
  int order = 1;      ///< 1 or 2: the trial's place within its phase
  StudyPhase phase = StudyPhase::kTask;
  std::optional<haptics::ForceModelKind> support;  ///< none: without support
  TrialResult result;
};

struct StudyOutput {
  std::vector<StudyTrial> trials;  ///< by operator, then procedure, then model (models order)
};

/// The trials of `spec` in the order RunStudy reports them, results empty.
std::vector<StudyTrial> PlanStudy(const StudySpec& spec);

/// The task of operator `operator_index` at procedure `procedure` (1-based): the targets moved by
/// that trial's aim errors.
TrialTask TrialTaskFor(const StudySpec& spec, int operator_index, int procedure);

/// Runs every trial of PlanStudy on `threads` threads (≥ 1). `progress`, when set, is called from
/// the calling thread with (trials done, trials in all) after each trial. Throws the first
/// exception a trial threw (after the others have stopped).
StudyOutput RunStudy(const StudySpec& spec, int threads, const std::function<void(int done, int total)>& progress = {});

}  // namespace hapnav::sim
