#include "sim/study/study_runner.h"

#include <atomic>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "sim/teleop/random.h"

namespace hapnav::sim {
namespace {

// Table 1: which procedures of each group have support.
bool HasSupport(int group, int procedure, bool practice) {
  const int p = practice ? procedure : procedure + 2;  // Proc. 3–4 are the task trials
  const bool second_of_pair = p == 2 || p == 4;
  return group == 1 ? second_of_pair : !second_of_pair;
}

}  // namespace

std::vector<StudyTrial> PlanStudy(const StudySpec& spec) {
  std::vector<StudyTrial> plan;
  const int procedures = spec.practice ? 4 : 2;
  for (int i = 0; i < spec.operators; ++i) {
    const int group = i < spec.operators / 2 ? 1 : 2;
    for (int proc = 1; proc <= procedures; ++proc) {
      StudyTrial t;
      t.operator_index = i;
      t.group = group;
      t.procedure = proc;
      const bool practice_trial = spec.practice && proc <= 2;
      t.phase = practice_trial ? StudyPhase::kPractice : StudyPhase::kTask;
      t.order = (proc - 1) % 2 + 1;
      if (!HasSupport(group, proc, spec.practice)) {
        plan.push_back(t);
        continue;
      }
      for (haptics::ForceModelKind kind : spec.models) {
        t.support = kind;
        plan.push_back(t);
      }
    }
  }
  return plan;
}

TrialTask TrialTaskFor(const StudySpec& spec, int operator_index, int procedure) {
  TrialTask task = spec.task.task;
  const int k = procedure - 1;
  const double sd = spec.task.aim_error_m * std::pow(spec.task.learning, k);
  SplitMix64 rng(
      DeriveSeed(DeriveSeed(spec.seed, static_cast<std::uint64_t>(operator_index)), static_cast<std::uint64_t>(k)));
  for (haptics::Vec3& p : task.targets_W) {
    const double dx = rng.Normal(), dy = rng.Normal(), dz = rng.Normal();
    p += sd * haptics::Vec3(dx, dy, dz);
  }
  return task;
}

StudyOutput RunStudy(const StudySpec& spec, int threads, const std::function<void(int, int)>& progress) {
  if (threads < 1) throw std::invalid_argument("RunStudy: threads must be >= 1");
  StudyOutput out;
  out.trials = PlanStudy(spec);
  const int total = static_cast<int>(out.trials.size());
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;
  std::condition_variable done_changed;
  int done = 0;
  std::exception_ptr first_error;
  // The scenario's files, loaded once for every trial (each builds its own world from them).
  const auto assets = std::make_shared<const ScenarioAssets>(LoadScenarioAssets(spec.scenario));

  auto work = [&] {
    for (int j = next++; j < total && !failed; j = next++) {
      StudyTrial& trial = out.trials[static_cast<std::size_t>(j)];
      try {
        ClosedLoopConfig config = spec.loop;
        config.support = trial.support;
        trial.result =
            RunClosedLoopTrial(spec.scenario, assets, config, spec.population.Draw(spec.seed, trial.operator_index),
                               TrialTaskFor(spec, trial.operator_index, trial.procedure));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!first_error) first_error = std::current_exception();
        failed = true;
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        ++done;
      }
      done_changed.notify_one();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::min(threads, std::max(1, total)); ++t) pool.emplace_back(work);
  {
    std::unique_lock<std::mutex> lock(mutex);
    int reported = 0;
    while (done < total && !failed) {
      done_changed.wait(lock, [&] { return done > reported || failed; });
      reported = done;
      if (progress && !failed) {
        lock.unlock();
        progress(reported, total);
        lock.lock();
      }
    }
  }
  for (std::thread& t : pool) t.join();
  if (first_error) std::rethrow_exception(first_error);
  return out;
}

}  // namespace hapnav::sim
