#include "sim/study/study_spec.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <stdexcept>

#include "haptics/device_profile.h"
#include "sim/common/input_file.h"

namespace hapnav::sim {
namespace fs = std::filesystem;
using haptics::Vec3;

namespace {

// Microsurgery scales the hand's motion down: 1:5 by default.
constexpr double kDefaultMotionScale = 0.2;

double InRange(const YamlMap& m, const std::string& key, double fallback, double lo, double hi) {
  const double v = m.Number(key, fallback);
  if (v < lo || v > hi) m.Fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

double Positive(const YamlMap& m, const std::string& key, double fallback) {
  const double v = m.Number(key, fallback);
  if (!(v > 0.0)) m.Fail(key, "must be > 0");
  return v;
}

void ReadTask(const YamlMap& m, StudyTaskSpec* spec, ClosedLoopConfig* loop) {
  TrialTask& t = spec->task;
  t.start_W = m.Vector3("start");
  t.start_at = m.Place("start");
  t.targets_W = m.Vectors3("targets");
  if (t.targets_W.empty()) m.Fail("targets", "needs at least one target");
  if (m.Boolean("return_to_start", true)) t.targets_W.push_back(t.start_W);
  t.dwell_s = InRange(m, "dwell", 0.5, 0.0, 60.0);
  t.tool_axis_W = m.Vector3("tool_axis", Vec3::UnitZ());
  if (t.tool_axis_W.norm() < 1e-9) m.Fail("tool_axis", "must not be zero");
  t.tool_axis_W.normalize();
  spec->aim_error_m = InRange(m, "aim_error", spec->aim_error_m, 0.0, 0.01);
  spec->learning = InRange(m, "learning", spec->learning, 0.0, 1.0);
  loop->max_duration_s = InRange(m, "max_duration", 60.0, 1e-3, 3600.0);
  loop->reach_tolerance_m = Positive(m, "reach_tolerance", 1e-3);
  m.Finish();
}

// A number in [lo, hi], refused with the key, the range, why, and the value given.
double Bounded(const YamlMap& m, const std::string& key, double fallback, double lo, double hi, const char* unit,
               const char* why) {
  const double v = m.Number(key, fallback);
  if (!(v >= lo && v <= hi)) m.Fail(key, fmt::format("must lie in [{:g}, {:g}]{}, got {:g}: {}", lo, hi, unit, v, why));
  return v;
}

void ReadTeleop(const YamlMap& m, ClosedLoopConfig* loop) {
  TeleopLinkConfig& link = loop->link;
  link.mapping.motion_scale =
      Bounded(m, "motion_scale", kDefaultMotionScale, kMinMotionScale, kMaxMotionScale, "",
              "surgical telemanipulators scale the hand's motion down (1:1 to 1:20); above 1 the slave amplifies the "
              "hand's tremor");
  link.mapping.force_scale = InRange(m, "force_scale", 1.0, 0.0, 100.0);
  constexpr const char* kWhyLatency =
      "per direction, up to ten times the 155 ms round trip of transatlantic telesurgery; beyond, it is move-and-wait, "
      "not teleoperation";
  const double latency = Bounded(m, "latency", 0.0, 0.0, kMaxLatencyS, " s", kWhyLatency);
  const double jitter = Bounded(m, "jitter", 0.0, 0.0, kMaxLatencyS, " s", kWhyLatency);
  const double loss = Bounded(m, "loss", 0.0, 0.0, kMaxPacketLoss, "",
                              "the link must deliver at least 500 of its 1000 updates a second, the slowest rate "
                              "haptic rendering of stiff contact runs at (at 1, nothing reaches the slave)");
  for (TeleopChannelConfig* c : {&link.master_to_slave, &link.slave_to_master}) {
    c->latency_s = latency;
    c->jitter_s = jitter;
    c->loss_probability = loss;
  }
  link.passivity.controller_enabled = m.Boolean("passivity_controller", false);
  m.Finish();
}

void ReadDistribution(const YamlMap& parent, const std::string& key, TruncatedNormal* d) {
  if (!parent.Has(key)) return;
  const YamlMap m = parent.Map(key);
  d->mean = m.Number("mean", d->mean);
  d->sd = m.Number("sd", d->sd);
  d->min = m.Number("min", d->min);
  d->max = m.Number("max", d->max);
  m.Finish();
  try {
    d->Validate(key.c_str());
  } catch (const std::invalid_argument& e) {
    parent.Fail(key, e.what());
  }
}

void ReadPopulation(const YamlMap& m, OperatorPopulation* p) {
  ReadDistribution(m, "hand_mass", &p->hand_mass_kg);
  ReadDistribution(m, "hand_stiffness", &p->hand_stiffness_N_per_m);
  ReadDistribution(m, "hand_damping", &p->hand_damping_N_s_per_m);
  ReadDistribution(m, "tremor_rms", &p->tremor_rms_m);
  ReadDistribution(m, "reaction_delay", &p->reaction_delay_s);
  ReadDistribution(m, "reaction_threshold", &p->reaction_threshold_N);
  ReadDistribution(m, "nominal_speed", &p->nominal_speed_m_per_s);
  p->base.reaction.full_N =
      p->base.reaction.threshold_N +
      Positive(m, "reaction_full_above_threshold", p->base.reaction.full_N - p->base.reaction.threshold_N);
  m.Finish();
}

// At the motion scale s the operator moves the handle |p_W − start| / s from the workspace's
// centre (the link's anchor) for a target at p_W: every target must lie within the device's
// workspace radius, else the task cannot be done at the master.
void CheckTaskFitsTheMaster(const StudySpec& s, const YamlMap& at) {
  const double scale = s.loop.link.mapping.motion_scale;
  const double radius = s.loop.device.profile.workspace_radius_m;
  double farthest = 0.0;
  for (const Vec3& p : s.task.task.targets_W) farthest = std::max(farthest, (p - s.task.task.start_W).norm());
  if (farthest / scale <= radius) return;
  const double needed = farthest / radius;
  const std::string message = fmt::format(
      "at motion scale {:g} the farthest target ({:.3g} mm from task.start) is {:.3g} mm from the start at the master, "
      "beyond the {} device's {:.3g} mm workspace radius: {}",
      scale, farthest * 1e3, farthest / scale * 1e3, s.loop.device.profile.name, radius * 1e3,
      needed <= kMaxMotionScale
          ? fmt::format("give a motion scale of at least {:.3g}", needed)
          : fmt::format("even at the largest motion scale, {:g}, it would not fit: bring task.start "
                        "and task.targets closer together",
                        kMaxMotionScale));
  if (at.Has("motion_scale")) at.Fail("motion_scale", message);
  throw ConfigError(InputPlace{s.file, 0, 0, "teleop.motion_scale"}, message);
}

}  // namespace

std::string OperatorsProblem(int operators) {
  if (operators >= 2 && operators % 2 == 0 && operators <= kMaxOperators) return {};
  return fmt::format("must be even, between 2 and {} (two equal groups, Table 1), got {}", kMaxOperators, operators);
}

StudySpec LoadStudy(const fs::path& file) {
  const YamlMap root = YamlMap::LoadFile(file);
  StudySpec s;
  s.file = file;
  const fs::path base = file.parent_path();
  s.scenario_file = base / root.String("scenario");
  if (const auto problem = InputFileProblem(s.scenario_file)) {
    root.Fail("scenario", (*problem == "no such file" ? std::string("file not found") : *problem) + ": " +
                              s.scenario_file.string());
  }
  s.scenario = LoadScenario(s.scenario_file);

  s.operators = root.Integer("operators", s.operators);
  if (const std::string problem = OperatorsProblem(s.operators); !problem.empty()) root.Fail("operators", problem);
  const int seed = root.Integer("seed", 1);
  if (seed < 0) root.Fail("seed", "must be >= 0");
  s.seed = static_cast<std::uint64_t>(seed);
  s.practice = root.Boolean("practice", true);
  if (root.Has("models")) {
    s.models.clear();
    for (const std::string& name : root.Strings("models")) {
      const auto kind = haptics::ParseForceModelKind(name);
      if (!kind) root.Fail("models", "unknown force model '" + name + "' (" + haptics::ForceModelNames() + ")");
      for (haptics::ForceModelKind k : s.models) {
        if (k == *kind) root.Fail("models", "'" + name + "' is listed twice");
      }
      s.models.push_back(*kind);
    }
    if (s.models.empty()) root.Fail("models", "needs at least one force model");
  }
  ReadTask(root.Map("task"), &s.task, &s.loop);

  if (root.Has("device")) {
    const YamlMap d = root.Map("device");
    const std::string profile = d.String("profile", "touch");
    try {
      s.loop.device.profile = haptics::FindDeviceProfile(profile);
    } catch (const std::invalid_argument& e) {
      d.Fail("profile", e.what());
    }
    d.Finish();
  }
  s.loop.link.mapping.motion_scale = kDefaultMotionScale;
  if (root.Has("teleop")) {
    const YamlMap teleop = root.Map("teleop");
    ReadTeleop(teleop, &s.loop);
    CheckTaskFitsTheMaster(s, teleop);
  } else {
    CheckTaskFitsTheMaster(s, root);
  }
  if (root.Has("population")) ReadPopulation(root.Map("population"), &s.population);
  // The passivity controller's damping bound (docs/teleop.md): about m/T with the hand's mass
  // (the population's mean, as the file sets it).
  s.loop.link.passivity.max_damping_N_s_per_m =
      (s.loop.device.profile.handle_mass_kg + s.population.hand_mass_kg.mean) / s.loop.link.period_s;
  try {
    s.population.Validate();
    s.loop.Validate();
  } catch (const std::invalid_argument& e) {
    root.Fail(root.Has("population") ? "population" : "teleop", e.what());
  }
  s.output_dir = fs::path("out") / file.stem();
  if (root.Has("output")) {
    const YamlMap out = root.Map("output");
    s.output_dir = out.String("dir", s.output_dir.string());
    out.Finish();
  }
  root.Finish();
  return s;
}

}  // namespace hapnav::sim
