// Accuracy of the clickable interface on the bundled views (perception issue, deliverable 6):
// the scenario camera's view of the synthetic anatomy, labelled from colour and depth only, scored
// against the renderer's object-id image (ground truth, read here and nowhere in the pipeline).
//
// Views: facial_nerve_head_on.yaml (the anatomy meshes) and volume_only_vestibulocochlear.yaml
// (the surfaces extracted from the label volume), both through the bundled `microscope` camera.
//
// Scoring an object (render id k): the union of the regions whose majority of pixels show k,
// against the pixels showing k. An object that an occluder cuts into pieces gives several
// regions, all counted; a region straddling two objects counts for the one it mostly shows.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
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
using accuracy::IoU;
using accuracy::MajorityMasks;

// Objects with fewer visible pixels are not scored (the rule): a 200-pixel disc is 16 px
// across, and the labeller assigns the pixels on both sides of every separating edge by waves
// (region_labeler.h, step 3), so a one-pixel ring of a smaller object — 4/d of its area for a
// disc of d pixels — can alone cost it more than the 10 % that IoU 0.9 allows.
constexpr int kMinVisible = 200;
// The acceptance threshold.
constexpr double kAcceptIoU = 0.9;

fs::path Bundled(const std::string& name) { return fs::path(HAPNAV_SOURCE_DIR) / "scenarios" / (name + ".yaml"); }

struct Score {
  std::string name;
  int visible = 0;
  double iou = 0.0;
};

std::vector<Score> ScoreView(const ScenarioView& view) {
  const std::map<int, cv::Mat> masks = MajorityMasks(view.regions, view.view.object_ids);
  std::vector<Score> out;
  for (std::size_t k = 0; k < view.tissue.names.size(); ++k) {
    const int id = static_cast<int>(k) + 1;
    const cv::Mat truth = view.view.object_ids == id;
    Score s{view.tissue.names[k], cv::countNonZero(truth), 0.0};
    const auto m = masks.find(id);
    if (m != masks.end()) s.iou = IoU(m->second, truth);
    out.push_back(s);
  }
  return out;
}

// The label names of a tissue (mesh label, or a volume object "label#id") and of a volume object.
std::string LabelOf(const std::string& name) { return name.substr(0, name.find('#')); }

class BundledView : public ::testing::TestWithParam<std::string> {};

const ScenarioView& ViewOf(const std::string& name) {
  static std::map<std::string, ScenarioView> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, PerceiveScenario(LoadScenario(Bundled(name)), "")).first;
  return it->second;
}

TEST_P(BundledView, EveryVisibleObjectHasIoUAtLeast0_9) {
  const ScenarioView& view = ViewOf(GetParam());
  std::printf("IoU per object, %s (camera %s, %dx%d px, %d regions):\n", GetParam().c_str(), view.camera.name.c_str(),
              view.view.colour.cols, view.view.colour.rows, view.regions.region_count());
  std::printf("  %-26s %9s %7s\n", "object", "visible", "IoU");
  int scored = 0;
  for (const Score& s : ScoreView(view)) {
    std::printf("  %-26s %9d %7.4f%s\n", s.name.c_str(), s.visible, s.iou,
                s.visible < kMinVisible ? "  (not scored)" : "");
    if (s.visible < kMinVisible) continue;
    ++scored;
    EXPECT_GE(s.iou, kAcceptIoU) << s.name << " (" << s.visible << " px)";
  }
  // The camera was placed so that every tissue, the nerves and the tumour above all, is in view.
  EXPECT_GE(scored, 5);
}

// Pixels where the surface is steeper than the labeller's depth tolerance allows between
// neighbours (EdgeTest::DepthSeparated between 4-neighbours, both ends of the edge). The labeller
// makes such pixels boundary pixels, never region interior (region_labeler.h: surfaces inclined
// beyond atan(depth_rel·f) = 61° at f = 600 px), and hands them to the neighbour nearest in depth
// and colour — at a silhouette that may be the tissue behind.
cv::Mat SteepBand(const cv::Mat& depth) {
  const perception::EdgeTest edge{perception::EdgeTolerances{}};
  cv::Mat steep = cv::Mat::zeros(depth.size(), CV_8UC1);
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const float z = depth.at<float>(v, u);
      if (!perception::HasSurface(z)) continue;
      const bool right = u + 1 < depth.cols && perception::HasSurface(depth.at<float>(v, u + 1)) &&
                         edge.DepthSeparated(z, depth.at<float>(v, u + 1));
      const bool down = v + 1 < depth.rows && perception::HasSurface(depth.at<float>(v + 1, u)) &&
                        edge.DepthSeparated(z, depth.at<float>(v + 1, u));
      // Both ends of a separating edge are boundary pixels (region_labeler.h, step 1).
      if (right) steep.at<std::uint8_t>(v, u) = steep.at<std::uint8_t>(v, u + 1) = 255;
      if (down) steep.at<std::uint8_t>(v, u) = steep.at<std::uint8_t>(v + 1, u) = 255;
    }
  }
  return steep;
}

// A click anywhere inside a scored object marks that object. "Inside": the object's id mask
// eroded by 2 pixels (a 5×5 square), since the labeller hands the pixels on both sides of a
// separating edge to whichever region reaches them first (region_labeler.h, step 3), so a pixel
// at the silhouette may belong to the neighbour — that is what the IoU above measures; and not
// in the steep band above, where the surface itself is too steep to hold a region. Every inside
// pixel is tried; the share of the visible pixels that is inside is printed.
TEST_P(BundledView, AClickInsideAnObjectMarksIt) {
  const ScenarioView& view = ViewOf(GetParam());
  ASSERT_TRUE(view.map.has_value());
  haptics::UntouchableField none;
  const perception::ClickMarker probe(*view.map, none, {});
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5));
  const cv::Mat steep = SteepBand(view.view.depth);
  for (std::size_t k = 0; k < view.tissue.names.size(); ++k) {
    const int id = static_cast<int>(k) + 1;
    const cv::Mat truth = view.view.object_ids == id;
    const int visible = cv::countNonZero(truth);
    if (visible < kMinVisible) continue;
    cv::Mat inside;
    cv::erode(truth, inside, kernel);
    inside &= ~steep;
    std::printf("%s, %-26s %6d of %6d visible pixels clicked (%.1f %%)\n", GetParam().c_str(),
                view.tissue.names[k].c_str(), cv::countNonZero(inside), visible,
                100.0 * cv::countNonZero(inside) / visible);
    int tried = 0, wrong = 0, unlabelled = 0;
    std::string first_wrong;
    for (int v = 0; v < inside.rows; ++v) {
      for (int u = 0; u < inside.cols; ++u) {
        if (!inside.at<std::uint8_t>(v, u)) continue;
        ++tried;
        const int region = view.regions.RegionAt(u, v);
        if (region == 0) {
          ++unlabelled;
          continue;
        }
        const int winner = probe.winner(region);
        if (LabelOf(view.ObjectName(winner)) != LabelOf(view.tissue.names[k])) {
          if (wrong++ == 0) {
            std::ostringstream where;
            where << "(" << u << ", " << v << ") → region " << region << " object '" << view.ObjectName(winner) << "'";
            first_wrong = where.str();
          }
        }
      }
    }
    EXPECT_GT(tried, 0) << view.tissue.names[k];
    // A pixel left unlabelled (region 0) is a click that changes nothing and says "background":
    // never a wrong mark. The labeller leaves interior pixels at 0 only where it drops a group of
    // small regions that stays below min_region_pixels and has no large neighbour (step 4): on
    // the voxel-terraced rim of a surface extracted from the volume. At most one such group per
    // object, so fewer than min_region_pixels (50) pixels.
    EXPECT_LT(unlabelled, perception::RegionLabelerConfig{}.min_region_pixels) << view.tissue.names[k];
    if (unlabelled > 0) std::printf("  %d inside pixels unlabelled (a click there changes nothing)\n", unlabelled);
    // On the mesh view no click may go wrong. On the volume view, whose surfaces are smoothed
    // voxel terraces (sim/scenario/scenario_view.h), a tissue may lose the few pixels of a shaded junction
    // crease to the region of the tissue it meets (region_labeler.h, step 3 hands crease pixels
    // to the neighbour nearest in colour): at most 1 in 1000 of its inside pixels.
    const bool from_volume = GetParam() == "volume_only_vestibulocochlear";
    const int allowed = from_volume ? tried / 1000 : 0;
    if (wrong > 0) std::printf("  %d of %d inside pixels mark another object (allowed %d)\n", wrong, tried, allowed);
    EXPECT_LE(wrong, allowed) << view.tissue.names[k] << ": " << wrong << " of " << tried << " inside pixels, first "
                              << first_wrong;
  }
}

// Labelling stability: the same view with the texture noise off, with twice the bundled noise,
// and under ±10 % light gives the same regions for every scored object: IoU ≥ 0.93 between the
// object's masks (MajorityMasks) of the two labellings. Why: ±10 % light changes the tissues'
// pairwise CIELAB ΔE by ≲ 10 % (each touching pair stays above T = 6), texture noise changes colour
// by ≲ 1.5 ΔE per pixel against T, and the depth image is the same, so the maps may differ only in the silhouette
// ring that step 3 assigns by waves: a one-pixel shift of one border of the thinnest scored object (the vessel, 1.2
// mm = 16 px wide at 0.075 mm/px) changes 1/16 of its mask: IoU 1 − 1/16 ≈ 0.94.
TEST_P(BundledView, LabellingIsStableUnderTextureNoiseAndLighting) {
  const Scenario s = LoadScenario(Bundled(GetParam()));
  const ScenarioView& base = ViewOf(GetParam());
  const std::map<int, cv::Mat> base_masks = MajorityMasks(base.regions, base.view.object_ids);
  struct Variant {
    const char* what;
    float noise;
    float light;
  };
  const ViewStyle bundled;
  for (const Variant& var :
       {Variant{"no texture", 0.0f, 1.0f}, Variant{"double texture", 2 * bundled.texture_noise, 1.0f},
        Variant{"light -10 %", bundled.texture_noise, 0.9f}, Variant{"light +10 %", bundled.texture_noise, 1.1f}}) {
    ViewStyle style;
    style.texture_noise = var.noise;
    style.light.intensity = var.light;
    const ScenarioView view = PerceiveScenario(s, "", style);
    const std::map<int, cv::Mat> masks = MajorityMasks(view.regions, view.view.object_ids);
    std::printf("%s, %s: %d regions (bundled style: %d)\n", GetParam().c_str(), var.what, view.regions.region_count(),
                base.regions.region_count());
    for (std::size_t k = 0; k < base.tissue.names.size(); ++k) {
      const int id = static_cast<int>(k) + 1;
      const int visible = cv::countNonZero(base.view.object_ids == id);
      if (visible < kMinVisible) continue;
      const auto a = base_masks.find(id);
      const auto b = masks.find(id);
      ASSERT_TRUE(a != base_masks.end() && b != masks.end()) << var.what << ": " << base.tissue.names[k];
      const double iou = IoU(a->second, b->second);
      std::printf("  %-26s IoU with the bundled labelling %.4f\n", base.tissue.names[k].c_str(), iou);
      EXPECT_GE(iou, 0.93) << var.what << ": " << base.tissue.names[k];
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Views, BundledView, ::testing::Values("facial_nerve_head_on", "volume_only_vestibulocochlear"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace hapnav::sim
