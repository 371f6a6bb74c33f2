// Accuracy of the clickable interface on the realistic view (issue 16, deliverable 4): the bundled
// scenario click_marks_realistic_facial_nerve.yaml's microscope view in its own style (`view`:
// the realistic palette — close, low-chroma tissue colours, wet highlights — the lamp's falloff
// and sensor noise σ = 2 levels) at three light levels, labelled from colour and depth only and scored
// against the renderer's object-id image (ground truth, read here only).
//
// Criteria (the issue's): every object with ≥ 200 visible pixels is covered by the union of the
// regions whose majority shows it with IoU ≥ 0.9; a click on a pixel inside it (its id mask
// eroded by 2 px, a 5×5 square) marks it — the voxel map's winner of the clicked region carries
// the object's label — in ≥ 99 % of the inside pixels, every one of which is tried.
//
// Why these hold at 0.6× light: the closest touching tissues, tumour and brainstem, differ by
// ΔE ≈ 9 there (13.6 at full light; ΔE scales about with the light) against T = 6, and depth
// separates most silhouettes anyway; sensor noise σ = 2 levels makes neighbour steps of ΔE ≈ 2
// rms, ≈ 1 after the labeller's 3×3 median, above T in well under 1 % of pairs, which only become
// boundary pixels. The nerves meet the brainstem at continuous depth, in shade: the crease rule
// separates them there (region_labeler.h).

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "perception/click_marker.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_view.h"
#include "tests/integration/region_masks.h"

namespace hapnav::sim {
namespace {

namespace fs = std::filesystem;
using accuracy::MajorityMasks;

constexpr int kMinVisible = 200;    // as perception_accuracy_test.cc
constexpr double kAcceptIoU = 0.9;  // the issue's
constexpr double kClickHitRate = 0.99;

fs::path Bundled(const std::string& name) { return fs::path(HAPNAV_SOURCE_DIR) / "scenarios" / (name + ".yaml"); }

std::string LabelOf(const std::string& name) { return name.substr(0, name.find('#')); }

class RealisticView : public ::testing::TestWithParam<float> {};

TEST_P(RealisticView, ObjectsAreFoundAndClicksMarkThem) {
  const float intensity = GetParam();
  const Scenario s = LoadScenario(Bundled("click_marks_realistic_facial_nerve"));
  ASSERT_TRUE(s.view.realistic);
  ViewStyle style = ScenarioViewStyle(s);
  ASSERT_GT(style.light.sensor_noise_levels, 0.0f);
  style.light.intensity = intensity;
  const ScenarioView view = PerceiveScenario(s, "", style);
  ASSERT_TRUE(view.map.has_value());
  const std::map<int, cv::Mat> masks = MajorityMasks(view.regions, view.view.object_ids);
  haptics::UntouchableField none;
  const perception::ClickMarker probe(*view.map, none, {});
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5));
  std::printf("light x%.2f: %d regions\n", intensity, view.regions.region_count());
  int scored = 0;
  for (std::size_t k = 0; k < view.tissue.names.size(); ++k) {
    const int id = static_cast<int>(k) + 1;
    const std::string& name = view.tissue.names[k];
    const cv::Mat truth = view.view.object_ids == id;
    const int visible = cv::countNonZero(truth);
    if (visible < kMinVisible) continue;
    ++scored;
    const auto m = masks.find(id);
    const double iou = m == masks.end() ? 0.0
                                        : static_cast<double>(cv::countNonZero(m->second & truth)) /
                                              cv::countNonZero(m->second | truth);
    cv::Mat inside;
    cv::erode(truth, inside, kernel);
    int tried = 0, hit = 0;
    std::string first_miss;
    for (int v = 0; v < inside.rows; ++v) {
      for (int u = 0; u < inside.cols; ++u) {
        if (!inside.at<std::uint8_t>(v, u)) continue;
        ++tried;
        const int region = view.regions.RegionAt(u, v);
        const std::string marked = region ? view.ObjectName(probe.winner(region)) : "";
        if (region != 0 && LabelOf(marked) == LabelOf(name)) {
          ++hit;
        } else if (first_miss.empty()) {
          first_miss = "(" + std::to_string(u) + ", " + std::to_string(v) + ") → region " + std::to_string(region) +
                       " marks '" + marked + "'";
        }
      }
    }
    const double rate = tried ? static_cast<double>(hit) / tried : 0.0;
    std::printf("  %-26s %6d px  IoU %.4f  clicks %d of %d mark it (%.2f %%)\n", name.c_str(), visible, iou, hit, tried,
                100.0 * rate);
    EXPECT_GE(iou, kAcceptIoU) << name << " at light x" << intensity;
    EXPECT_GT(tried, 0) << name;
    EXPECT_GE(rate, kClickHitRate) << name << " at light x" << intensity << ", first miss " << first_miss;
  }
  // The camera sees the brainstem, three nerves, the vessel and the tumour.
  EXPECT_GE(scored, 5);
}

INSTANTIATE_TEST_SUITE_P(LightLevels, RealisticView, ::testing::Values(0.6f, 0.8f, 1.0f),
                         [](const auto& info) { return "x" + std::to_string(static_cast<int>(info.param * 100)); });

}  // namespace
}  // namespace hapnav::sim
