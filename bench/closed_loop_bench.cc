// docs/design.md §9: simulation speed of a closed-loop scenario against real time, and against bare Bullet
// stepping of the same world (target ≥ 20× real time, haptics adding ≤ 50 % to a bare step).
// Scene: the default scenario (scenarios/facial_nerve_head_on.yaml): the 6-DoF arm, the six
// tissue colliders of the synthetic anatomy, 26 satellites.

#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <memory>
#include <string>

#include "haptics/voxel_distance_field.h"
#include "sim/io/mesh_loader.h"
#include "sim/robot/robot_model.h"
#include "sim/robot/slave_world.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_runner.h"

namespace hapnav {
namespace {

const std::string kScenario = std::string(HAPNAV_SOURCE_DIR) + "/scenarios/facial_nerve_head_on.yaml";

// The whole run (setup, every tick, metrics) with the scenario's models, or max_normal only.
void BM_ScenarioRun(benchmark::State& state) {
  sim::Scenario s = sim::LoadScenario(kScenario);
  if (state.range(0) == 1) s.models = {haptics::ForceModelKind::kMaxNormal};
  const bool setup_only = state.range(1) == 1;
  if (setup_only) s.duration_s = sim::SlaveWorld::kStepS;  // one tick: what the run costs before its loop
  long ticks = 0;
  double simulated = 0.0;
  for (auto _ : state) {
    const sim::RunOutput out = sim::RunScenario(s);
    ticks = static_cast<long>(out.ticks.size());
    simulated = out.duration_s;
    benchmark::DoNotOptimize(out.models.data());
  }
  state.counters["ticks"] = static_cast<double>(ticks);
  state.counters["simulated_s"] = simulated;
  state.SetLabel(std::string(state.range(0) == 1 ? "max_normal only" : "the scenario's models") +
                 (setup_only ? ", setup and one tick" : ", whole run"));
}
BENCHMARK(BM_ScenarioRun)->Args({0, 0})->Args({1, 0})->Args({0, 1})->Unit(benchmark::kMillisecond)->Iterations(3);

double ProcessCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The run's 1 kHz loop alone, without setup and metrics: CPU time from the first progress report
// (after n/100 ticks) to the last (tick n), per tick. Reported as manual time; x_real_time is
// 1 ms over it.
// The second argument, 1, streams the run (RunScenario with a sink that keeps nothing, as
// `hapnav run` streams to ticks.csv): the loop without the held form's per-tick copies, whose
// allocations and page faults vary with the machine's memory state.
class DiscardTicks final : public sim::TickSink {
 public:
  void Begin(const sim::RunOutput&) override {}
  void Tick(const sim::TickRecord& tick, std::span<const haptics::ForceResult> results) override {
    ticks_ += 1;
    benchmark::DoNotOptimize(tick.tool_distance_m + results.front().force_W.x());
  }
  long ticks() const { return ticks_; }

 private:
  long ticks_ = 0;
};

void BM_ScenarioTickLoop(benchmark::State& state) {
  sim::Scenario s = sim::LoadScenario(kScenario);
  if (state.range(0) == 1) s.models = {haptics::ForceModelKind::kMaxNormal};
  const bool streamed = state.range(1) == 1;
  double per_tick = 0.0;
  for (auto _ : state) {
    double first_t = -1.0, first_fraction = 0.0, last_t = 0.0;
    auto progress = [&](double fraction) {
      const double now = ProcessCpuSeconds();
      if (first_t < 0) first_t = now, first_fraction = fraction;
      last_t = now;
    };
    DiscardTicks sink;
    const sim::RunOutput out = streamed ? sim::RunScenario(s, sink, progress) : sim::RunScenario(s, progress);
    const double run_ticks = streamed ? static_cast<double>(sink.ticks()) : static_cast<double>(out.ticks.size());
    // The fractions are of the most ticks the run may take (the hold may end sooner).
    const double most =
        std::max(1.0, std::round((s.duration_s > 0 ? s.duration_s : sim::TrajectoryEnd(s.trajectory) + s.max_hold_s) /
                                 sim::SlaveWorld::kStepS));
    const double ticks = run_ticks - first_fraction * most;
    per_tick = (last_t - first_t) / ticks;
    state.SetIterationTime(per_tick);
  }
  state.counters["x_real_time"] = sim::SlaveWorld::kStepS / per_tick;
  state.SetLabel(std::string(state.range(0) == 1 ? "max_normal only" : "the scenario's models") +
                 (streamed ? ", streamed" : ", held") + ", CPU time per tick of the run's loop");
}
BENCHMARK(BM_ScenarioTickLoop)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Args({1, 1})
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(3);

// The same world as the run builds (arm, tool, satellites, the six tissue meshes), stepped by
// Bullet alone: joint control and one stepSimulation per tick, no contact monitor, no haptics.
struct World {
  sim::RobotModel model;
  std::unique_ptr<sim::SlaveWorld> slave;
  World() {
    const sim::Scenario s = sim::LoadScenario(kScenario);
    model = sim::LoadRobotModel(s.robot.urdf, s.robot.package_path);
    sim::SlaveWorldConfig wc;
    wc.X_WB = s.robot.X_WB;
    wc.tool_link = s.robot.tool_link;
    wc.X_LT = s.robot.X_LT;
    wc.tool = s.tool;
    slave = std::make_unique<sim::SlaveWorld>(model, wc, haptics::MakeLayout(s.haptics.tool, s.haptics.layout));
    haptics::VoxelFieldConfig fo;
    fo.padding_m = 1e-3;
    for (const sim::AnatomyMeshSpec& m : s.meshes) {
      const haptics::TriangleMesh mesh = sim::LoadMesh(m.file).mesh;
      slave->AddTissue(m.label, mesh,
                       std::make_shared<haptics::VoxelDistanceField>(
                           haptics::VoxelDistanceField::FromClosedMesh(mesh, 0.25e-3, fo)));
    }
    std::vector<double> kp(model.joints.size(), 1.0), kd(model.joints.size(), 0.1);
    slave->robot().SetJointTargets(slave->robot().JointPositions(), kp, kd);
  }
};

void BM_BareBulletStep(benchmark::State& state) {
  static World w;
  for (auto _ : state) {
    w.slave->robot().ApplyJointControl();
    w.slave->world()->stepSimulation(btScalar(sim::SlaveWorld::kStepS), 0);
  }
  state.SetLabel("joint control + one 1 ms btMultiBodyDynamicsWorld step");
}
BENCHMARK(BM_BareBulletStep)->Unit(benchmark::kMicrosecond);

void BM_SlaveWorldStep(benchmark::State& state) {
  static World w;
  for (auto _ : state) w.slave->Step();
  state.SetLabel("SlaveWorld::Step: the bare step + tool and satellite placement + the contact monitor");
}
BENCHMARK(BM_SlaveWorldStep)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace hapnav
