// Every bundled scenario, and two on the real files of ../shared/data/real, run in the Bullet
// world against the claims of tests/stability that carry over to a closed-loop run, and the two
// readings of "touching" against each other.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "haptics/unfelt_contact.h"
#include "sim/io/volume_loader.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_runner.h"

namespace hapnav::sim {
namespace {

namespace fs = std::filesystem;
using haptics::ForceModelKind;

// Scenario files by name: the bundled ones (scenarios/), and two on the real files of
// ../shared/data/real (tests/data/real_scenarios/), which skip when that folder is absent.
const fs::path kRealDataDir = HAPNAV_REAL_DATA_DIR;
const std::vector<std::string> kRealScenarios = {"real_kuka_kidney", "real_arm_brain1"};

fs::path ScenarioPath(const std::string& name) {
  if (name.rfind("real_", 0) == 0)
    return fs::path(HAPNAV_SOURCE_DIR) / "tests/data/real_scenarios" / (name.substr(5) + ".yaml");
  return fs::path(HAPNAV_SOURCE_DIR) / "scenarios" / (name + ".yaml");
}

std::vector<std::string> Scenarios() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(fs::path(HAPNAV_SOURCE_DIR) / "scenarios")) {
    // Hidden files are not bundled: tests/apps/check_cli_test.py writes its broken copies as
    // .broken_PID.yaml beside the originals while ctest may be enumerating this folder.
    const std::string stem = entry.path().stem().string();
    if (entry.path().extension() == ".yaml" && stem.front() != '.') names.push_back(stem);
  }
  std::sort(names.begin(), names.end());
  names.insert(names.end(), kRealScenarios.begin(), kRealScenarios.end());
  return names;
}

struct Bundled {
  Scenario scenario;
  RunOutput run;
};

// One run per scenario, shared by the tests below.
const Bundled& RunBundled(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Bundled>> cache;
  auto& slot = cache[name];
  if (!slot) {
    slot = std::make_unique<Bundled>();
    slot->scenario = LoadScenario(ScenarioPath(name));
    slot->run = RunScenario(slot->scenario);
  }
  return *slot;
}

const ModelRun* Find(const RunOutput& r, ForceModelKind kind) {
  for (const ModelRun& m : r.models) {
    if (m.kind == kind) return &m;
  }
  return nullptr;
}

// A voxel field's zero level lies within half a voxel diagonal of the true surface: √3/2 · 0.25 mm
// = 0.22 mm for the bundled anatomy, |spacing|/2 in general. The tool-surface distance samples the
// tool's surface about every 0.38 mm (2 000 points on ≈ 290 mm²), so its minimum can exceed the
// true one by up to half that spacing times the slope, 0.19 mm (× L on a voxel field).
constexpr double kSurfaceSampleError_m = 0.19e-3;

// Each pass of the untouchable fields' [1 2 1]/4 smoothing adds (h²/4)·∇²φ to φ, and ∇²φ = 1/R at
// the surface of a tube of radius R: the zero level moves in by h²/(4R) per pass, at most
// 0.031 mm for h = 0.25 mm and the thinnest nerve of the anatomy (R = 0.5 mm).
constexpr double kThinnestNerveRadius_m = 0.5e-3;

// The voxel spacings (m) of every field the scenario builds: each mesh's `voxel`, the volume's.
std::vector<haptics::Vec3> VoxelSpacings(const Scenario& s) {
  std::vector<haptics::Vec3> out;
  for (const AnatomyMeshSpec& m : s.meshes) out.push_back(haptics::Vec3::Constant(m.voxel_m));
  if (!s.volume.file.empty()) out.push_back(LoadLabelVolume(s.volume.file).volume.spacing());
  return out;
}

double FieldError(const std::vector<haptics::Vec3>& spacings) {
  double e = 0.0;
  for (const haptics::Vec3& h : spacings) e = std::max(e, h.norm() / 2);
  return e;
}

// How far the smoothing moves the untouchable fields' zero level (the contact monitor's fields
// are not smoothed).
double SmoothingShift(const Scenario& s, const std::vector<haptics::Vec3>& spacings) {
  double h = 0.0;
  for (const haptics::Vec3& spacing : spacings) h = std::max(h, spacing.maxCoeff());
  return s.field_smoothing_passes * h * h / (4 * kThinnestNerveRadius_m);
}

// Whether collider `name` (a mesh label, a label-table name, "label#id" or "label_N") is untouchable.
bool IsUntouchable(const Scenario& s, const std::string& name) {
  const std::size_t hash = name.find('#');
  const std::string label = name.substr(0, hash);
  const auto& labels = s.untouchable.labels;
  if (std::find(labels.begin(), labels.end(), label) != labels.end()) return true;
  if (hash == std::string::npos) return false;
  const int id = std::stoi(name.substr(hash + 1));
  return std::find(s.untouchable.objects.begin(), s.untouchable.objects.end(), id) != s.untouchable.objects.end();
}

class BundledScenario : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (GetParam().rfind("real_", 0) == 0 && !fs::is_directory(kRealDataDir))
      GTEST_SKIP() << "real data not present: " << kRealDataDir;
  }
};

TEST_P(BundledScenario, EveryModelSendsFiniteForcesWithoutFault) {
  const RunOutput& r = RunBundled(GetParam()).run;
  ASSERT_FALSE(r.ticks.empty());
  ASSERT_FALSE(r.models.empty());
  for (const ModelRun& m : r.models) {
    ASSERT_EQ(m.results.size(), r.ticks.size());
    for (std::size_t i = 0; i < m.results.size(); ++i) {
      ASSERT_TRUE(m.results[i].force_W.allFinite()) << haptics::ToString(m.kind) << " tick " << i;
      ASSERT_TRUE(m.results[i].torque_W.allFinite()) << haptics::ToString(m.kind) << " tick " << i;
      ASSERT_FALSE(m.results[i].fault) << haptics::ToString(m.kind) << " tick " << i;
    }
  }
}

// A satellite lies δ from the tool surface and its stalk within δ of it; φ is L-Lipschitz (the
// field's bound), so with the sampled tool surface more than L·(δ + sample error) + m from the
// region no satellite or stalk reads x > 0: the aura models are silent (approach test).
TEST_P(BundledScenario, AuraModelsAreSilentBeyondTheAura) {
  const Bundled& b = RunBundled(GetParam());
  const double L = b.run.untouchable_lipschitz;
  ASSERT_GE(L, 1.0);
  const double reach = L * (b.scenario.haptics.layout.aura_m + kSurfaceSampleError_m) + b.scenario.haptics.margin_m;
  int far_ticks = 0;
  for (ForceModelKind kind :
       {ForceModelKind::kMaxNormal, ForceModelKind::kSum, ForceModelKind::kVps10, ForceModelKind::kMean}) {
    const ModelRun* m = Find(b.run, kind);
    if (!m) continue;
    for (std::size_t i = 0; i < b.run.ticks.size(); ++i) {
      if (b.run.ticks[i].tool_distance_m <= reach) continue;
      ++far_ticks;
      ASSERT_EQ(m->results[i].force_W.norm(), 0.0) << haptics::ToString(kind) << " t = " << b.run.ticks[i].t_s;
    }
  }
  RecordProperty("far_ticks", far_ticks);
}

// The net-limited max-normal rule: |F| = min(max|f_i|, |Σf_i|) over the same satellites as sum
// and mean, so |F_mean| = |Σf|/N_c ≤ |F_max_normal| ≤ |F_sum| = |Σf| at every tick.
TEST_P(BundledScenario, MaxNormalLiesBetweenMeanAndSum) {
  const RunOutput& r = RunBundled(GetParam()).run;
  const ModelRun* mn = Find(r, ForceModelKind::kMaxNormal);
  const ModelRun* sum = Find(r, ForceModelKind::kSum);
  const ModelRun* mean = Find(r, ForceModelKind::kMean);
  if (!mn || !sum || !mean) GTEST_SKIP() << GetParam() << " does not run max_normal, sum and mean";
  for (std::size_t i = 0; i < r.ticks.size(); ++i) {
    const double f = mn->results[i].force_W.norm();
    // 1e-12 N: rounding of the three sums of the same terms.
    ASSERT_LE(f, sum->results[i].force_W.norm() + 1e-12) << "t = " << r.ticks[i].t_s;
    ASSERT_GE(f, mean->results[i].force_W.norm() - 1e-12) << "t = " << r.ticks[i].t_s;
  }
}

// The paper's claim (§3-3, Fig. 6): taking the largest satellite force instead of the sum keeps the
// force from jumping as points enter and leave contact.
TEST_P(BundledScenario, MaxNormalJumpsNoMoreThanSum) {
  const RunOutput& r = RunBundled(GetParam()).run;
  const ModelRun* mn = Find(r, ForceModelKind::kMaxNormal);
  const ModelRun* sum = Find(r, ForceModelKind::kSum);
  if (!mn || !sum) GTEST_SKIP() << GetParam() << " does not run max_normal and sum";
  EXPECT_LE(mn->metrics.jump_N_per_mm, sum->metrics.jump_N_per_mm * (1.0 + 1e-9));
  EXPECT_LE(mn->metrics.peak_N, sum->metrics.peak_N * (1.0 + 1e-9));
}

// Two independent readings of "the tool is in untouchable tissue": the contact monitor (each
// collider's field, voxelised from its mesh or taken from the volume) and the tool-surface
// distance to the untouchable field (from the volume). They are built from different samplings
// of the same anatomy, so each must see a contact the other sees deeper than both field errors
// and the untouchable fields' smoothing shift.
TEST_P(BundledScenario, ContactMonitorAgreesWithTheUntouchableDistance) {
  const Bundled& b = RunBundled(GetParam());
  // Clicks change the untouchable set mid-run; tests/integration/scenario_clicks_test.cc.
  if (!b.scenario.untouchable.clicks.empty()) GTEST_SKIP() << GetParam() << " marks its tissue by clicks";
  std::vector<std::size_t> untouchable;
  for (std::size_t c = 0; c < b.run.tissue_names.size(); ++c) {
    if (IsUntouchable(b.scenario, b.run.tissue_names[c])) untouchable.push_back(c);
  }
  ASSERT_FALSE(untouchable.empty());
  const std::vector<haptics::Vec3> spacings = VoxelSpacings(b.scenario);
  const double slack = 2 * FieldError(spacings) + SmoothingShift(b.scenario, spacings) +
                       b.run.untouchable_lipschitz * kSurfaceSampleError_m;
  for (const TickRecord& t : b.run.ticks) {
    double deepest = 0.0;
    for (std::size_t c : untouchable) deepest = std::max(deepest, t.penetration_m[c]);
    if (deepest > slack) {
      ASSERT_LT(t.tool_distance_m, 0.0) << "t = " << t.t_s;
    }
    if (t.tool_distance_m < -slack) {
      ASSERT_GT(deepest, 0.0) << "t = " << t.t_s;
    }
  }
}

// Nothing unfelt goes unreported: the run's count is the rule (haptics/unfelt_contact.h) over its
// own ticks. And on the bundled scenarios whose contact is one-sided nothing goes unfelt for the
// paper's model: max_normal's satellites face the contact — the tip head-on (cube26's bottom
// satellite faces it squarely and reads about m + δ + d), the shaft under 12 rings of 8 — so no
// tick in contact has |F| below half of g(m + δ + d). nerve_gap_opposed is the exception, and the
// count says so: the shaft passes between two nerves, touching them between cube26's satellites
// (its largest satellite reads about 1 mm where the owed 2.06 mm would be felt), and where it
// touches both the max-normal rule's net-force limit cancels the two sides by design
// (docs/force-models.md, opposed contacts).
TEST_P(BundledScenario, MaxNormalLeavesNoOneSidedContactUnfelt) {
  const Bundled& b = RunBundled(GetParam());
  const RunOutput& r = b.run;
  const ModelRun* mn = Find(r, ForceModelKind::kMaxNormal);
  if (!mn) GTEST_SKIP() << GetParam() << " does not run max_normal";
  RecordProperty("contact_ticks", static_cast<int>(mn->unfelt.contact_ticks));
  RecordProperty("unfelt_contact_ticks", static_cast<int>(mn->unfelt.unfelt_ticks));
  const haptics::UnfeltContactRule rule(b.scenario.haptics.mapping, b.scenario.haptics.margin_m,
                                        b.scenario.haptics.layout.aura_m);
  std::int64_t unfelt = 0;
  for (std::size_t i = 0; i < r.ticks.size(); ++i) {
    const double depth = std::max(0.0, -r.ticks[i].tool_distance_m);
    if (rule.Unfelt(depth, mn->results[i].force_W.norm())) ++unfelt;
  }
  EXPECT_EQ(unfelt, mn->unfelt.unfelt_ticks);
  if (GetParam() == "nerve_gap_opposed") {
    EXPECT_GT(mn->unfelt.unfelt_ticks, 0) << "the gap's contacts between cube26's satellites went unreported";
  } else {
    EXPECT_EQ(mn->unfelt.unfelt_ticks, 0)
        << mn->unfelt.contact_ticks << " ticks in contact, deepest unfelt " << mn->unfelt.deepest_unfelt_m << " m";
  }
}

INSTANTIATE_TEST_SUITE_P(Scenarios, BundledScenario, ::testing::ValuesIn(Scenarios()),
                         [](const auto& info) { return info.param; });

// Paper §3-1 (b): the tool's 3D shape matters. The shaft, not the tip, approaches the trigeminal
// nerve, so a single point at the tip feels nothing while the satellites on the shaft do.
TEST(BundledShaftScenario, OnlyTheToolsShapeFeelsANerveAlongTheShaft) {
  const RunOutput& r = RunBundled("shaft_on_trigeminal").run;
  const ModelRun* tip = Find(r, ForceModelKind::kTipProbe);
  const ModelRun* mn = Find(r, ForceModelKind::kMaxNormal);
  ASSERT_TRUE(tip && mn);
  EXPECT_EQ(tip->metrics.peak_N, 0.0);
  // The shaft goes into the nerve (tool distance < 0), so at least one satellite on the shaft side
  // reads its full aura δ: |F| ≥ k·δ·(1 − 0.1) with 10 % for the satellites' spacing.
  EXPECT_LT(std::min_element(r.ticks.begin(), r.ticks.end(),
                             [](const auto& a, const auto& b) { return a.tool_distance_m < b.tool_distance_m; })
                ->tool_distance_m,
            0.0);
  EXPECT_GT(mn->metrics.peak_N, 350.0 * 2e-3 * 0.9);
  EXPECT_FALSE(r.contacts.empty());
}

// The tool entering the gap between the facial and vestibulocochlear nerves, which lie on either
// side of it along y: each nerve pushes the tool away from itself, so the lateral force takes both
// signs during the descent, each beyond a tenth of the model's peak.
TEST(BundledGapScenario, BothNervesPushTheTool) {
  const RunOutput& r = RunBundled("nerve_gap_opposed").run;
  const ModelRun* mn = Find(r, ForceModelKind::kMaxNormal);
  ASSERT_TRUE(mn);
  double most_negative = 0.0, most_positive = 0.0;
  for (const auto& f : mn->results) {
    most_negative = std::min(most_negative, f.force_W.y());
    most_positive = std::max(most_positive, f.force_W.y());
  }
  EXPECT_LT(most_negative, -0.1 * mn->metrics.peak_N);
  EXPECT_GT(most_positive, 0.1 * mn->metrics.peak_N);
}

}  // namespace
}  // namespace hapnav::sim
