#pragma once
// Region labelling of one view from colour and depth only (paper §3-2, "Fast Labeling Algorithm";
// docs/design.md §8, §9: ≤ 3 ms for 640×480 on one core). Never reads an object-id image.
//
// The edge rule. Two 4-neighbouring pixels p, q (colours in CIELAB after a 3×3 median of each
// channel, perception/lab_colour.h ToEdgeLab8; depths z in metres) lie in different regions ("the edge p–q is
// separating") when either has no surface (depth 0, NaN or inf), or
//   colour:  ΔE*ab(p, q)  >  T                       (CIE76, the Euclidean distance in L*a*b*)
//   depth:   |z_p − z_q|  >  depth_abs_m + depth_rel · min(z_p, z_q)
//   crease:  |(z_q' − z_q) − (z_p − z_p')|  >  crease_rel · min(z_p, z_q)
// with T = delta_e, and p', q' the pixels beyond p and q on the line through them (all four with a
// surface; near the image border the crease rule is skipped). The colour rule sees every difference a person sees —
// lightness, saturation (chroma) and hue alike — in one unit: ΔE ≈ 2.3 is a just-noticeable difference between two
// patches side by side, ΔE ≈ 5 one noticed at a glance.
//
// Why CIE76 and not CIEDE2000: the rule compares *neighbours*, and the question at an edge is
// "is this step bigger than T", with T a few JNDs. CIEDE2000's corrections (weights that shrink
// lightness, chroma and hue differences of light, saturated colours; the rotation term of the
// blues) matter most near one JND; CIE76 is three integer differences and a sum of squares
// (exact in int32 and vectorised: the labelling budget is 3 ms for 640×480, and CIEDE2000 costs
// trigonometry per pixel pair). CIE76 over-weights chroma differences of saturated colours, which
// errs on the side of separating them.
//
// Why T = 6. Above: 8-bit quantisation (one level is ΔE 0.4–0.5), sensor noise (σ = 2 levels
// per channel gives neighbour differences of about ΔE 2 rms; the 3×3 median cuts that to ≈ 1, so
// pairs above 6 are rare and only make boundary pixels, which step 3 assigns), the renderer's
// texture noise (≲ 1 ΔE per pixel) and JPEG at quality 95 on a flat area (ringing of 1–3 levels).
// Smooth shading and specular highlights change colour by a few ΔE per pixel at most, except at
// grazing angles near a silhouette, where the depth and crease rules already make boundary
// pixels; neighbours are compared with each other, never with a region's mean, so slow gradients
// never accumulate into a cut. Below: the smallest difference the tests must see — a step
// blurred over two pixels (JPEG, antialiasing) must still exceed T in one pixel pair, so a step
// of ΔE ≥ 2T = 12 always separates, and the realistic palette's closest touching tissues
// (tumour and brainstem, 13.6 at full light) separate by colour where depth does not. Sharp
// steps between 6 and 12 separate too (a rendered view samples pixel centres: no blur).
//
// A step in lightness alone is an edge: a white disc on grey separates exactly as a red one does.
// The price is that a *discontinuity* of shading on one surface — the crease between two flat
// facets of a coarse mesh, the rim of a cast shadow — separates as well, as a person sees it;
// the renderer therefore shades smoothly (interpolated vertex normals, offscreen_renderer.h).
//
// The crease rule finds where two surfaces meet at continuous depth — a nerve entering the
// brainstem — from the change of the depth's slope across the edge, which colour alone misses
// where both tissues lie in shade (both near black, ΔE < T). A slope dz/du changes by about
// (z/f)·Δ(tan φ) per pixel; crease_rel = 0.002 is a change of tan φ of 1.2 at f = 600 px (a bend
// of ≳ 50° seen head-on), while a smooth tube of radius R pixels bends by Δ(tan φ) ≈ 1/(R cos³φ)
// per pixel: below 1.2 for R = 10 px up to φ ≈ 25° off its axis — beyond that, near its
// silhouette, its pixels become boundary pixels, joined to the tube in step 3 like the steep
// patches of the depth rule. Crease edges count as depth edges in step 4 but not in step 3's
// second stage, which crosses them toward the neighbour nearest in colour.
//
// The depth tolerance grows with depth because a surface inclined at angle φ to the image plane
// steps by about z·tanφ/f per pixel: depth_rel = 0.003 keeps surfaces up to atan(0.003·f) — 61° at
// f = 600 px, 75° at f = 1200 px — free of depth edges, and still splits a 1.5 mm nerve from the
// tissue 0.75 mm behind its silhouette for z ≤ (0.75 − 0.2) mm / 0.003 = 0.18 m. Steeper patches
// become boundary pixels (below), not regions.
//
// The algorithm, linear in the pixel count:
//  1. Boundary pixels: every pixel with a separating edge to any 4-neighbour (both ends of every
//     separating edge), and every pixel without a surface. The rest is the interior mask.
//  2. Connected components of the interior, 8-connected (cv::connectedComponents). This is safe:
//     two diagonal interior pixels share a 4-neighbour whose edges to both are, by the definition
//     of interior, non-separating, so 8-connectivity joins only pixels that a chain of
//     non-separating edges joins too; it keeps thin diagonal structures in one piece where
//     4-connectivity would cut them at every stair step. (Not connectedComponentsWithStats: its
//     statistics, a double-precision centroid sum per pixel, cost several times the labelling;
//     one run-length sweep gathers what steps 3–4 need.)
//  3. Boundary pixels join a neighbouring region in breadth-first waves (each pixel sees only the
//     labels of earlier waves, so the result does not depend on scan order): first through
//     non-separating edges, then through edges that only colour separates (a pixel straddling a
//     colour edge, a noise speck), each to the neighbour nearest in ΔE, then — for pixels still
//     cut off, e.g. steep patches — to the neighbour nearest in depth (ΔE breaks ties). Regions
//     thus cover their objects up to their edges.
//     Surface pixels with no path to any region (an isolated speck thinner than 3 pixels) stay 0.
//  4. Regions of fewer than min_region_pixels pixels merge into a neighbouring region: one sharing
//     border that the edge rule does not separate before others (a piece cut off by noise rejoins
//     its own tissue, even when that piece is small too), then large neighbours before small ones,
//     then the most such border, the most border depth does not separate, the most border; groups
//     of small regions that stay small and have no large neighbour are dropped to 0. Or, with SmallRegionPolicy::kDrop, all are dropped.
//  5. Ids are renumbered 1..N in raster order of each region's first pixel; statistics computed.
//
// Known limits: a structure at most 2 pixels wide has no interior and is absorbed by a neighbour
// (the median removes 1-pixel-wide ones from the colour the rule sees); a tube ≲ 12 pixels across
// under steep side light shades by more than T per pixel near its rims and may split along its
// length (the strips stay one object's: the voxel map links them to it);
// a colour step blurred over k pixels (antialiasing; the renderer samples pixel centres, so it has
// none) separates only where each pixel's share of the step exceeds T; two touching tissues
// within ΔE T of each other at continuous depth form one region; an object that
// an occluder cuts into several visible pieces gives one region per piece (the 2D–3D map links
// them to the same object).

#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "perception/lab_colour.h"
#include "perception/region_map.h"

namespace hapnav::perception {

/// Tolerances of the edge rule above.
struct EdgeTolerances {
  /// T, CIE76 ΔE*ab, finite, ∈ [0, 400]: the largest colour difference between neighbouring
  /// pixels within a region (see "Why T = 6" above).
  double delta_e = 6.0;
  double depth_abs_m = 0.2e-3;  ///< m, finite, ≥ 0
  double depth_rel = 0.003;     ///< finite, ≥ 0, times the nearer depth
  /// > 0, times the nearer depth: the largest change of the depth's slope (m per pixel) across an
  /// edge within a region; +inf switches the crease rule off.
  double crease_rel = 0.002;

  /// Throws std::invalid_argument "OWNER: PREFIXFIELD must be RULE, got VALUE" when a tolerance is
  /// out of range; a config holding tolerances passes its own name and "edges.".
  void Validate(std::string_view owner = "EdgeTolerances", std::string_view prefix = "") const;
};

/// The edge rule: the single definition that the labeler and the grower apply. Colours are 8-bit
/// Lab pixels (3 bytes, perception/lab_colour.h: ToLab8 of the RGB8 view).
class EdgeTest {
 public:
  /// Throws std::invalid_argument (EdgeTolerances::Validate) for bad tolerances.
  explicit EdgeTest(const EdgeTolerances& tolerances);

  /// Colour rule on two 8-bit Lab pixels: ΔE*ab > T, decided exactly in integers.
  bool ColourSeparated(const std::uint8_t* lab_p, const std::uint8_t* lab_q) const {
    return ScaledDeltaE2(lab_p, lab_q) > scaled_threshold_;
  }
  /// Depth rule; true when either pixel has no surface.
  bool DepthSeparated(float z_p, float z_q) const {
    // Without branches (step 3 calls it for every neighbour): the step is computed for any
    // depths, and ignored when either has no surface.
    const double a = z_p, b = z_q;
    const bool step = (a > b ? a - b : b - a) > depth_abs_m_ + depth_rel_ * (a < b ? a : b);
    return !(HasSurface(z_p) & HasSurface(z_q)) | step;
  }
  bool Separated(const std::uint8_t* lab_p, const std::uint8_t* lab_q, float z_p, float z_q) const {
    return DepthSeparated(z_p, z_q) || ColourSeparated(lab_p, lab_q);
  }
  double DepthTolerance(double z_near_m) const { return depth_abs_m_ + depth_rel_ * z_near_m; }

  double delta_e() const { return delta_e_; }
  /// ⌊2601·T²⌋: ColourSeparated ⟺ ScaledDeltaE2 > this (ScaledDeltaE2 is an integer).
  std::int32_t scaled_threshold() const { return scaled_threshold_; }
  double depth_abs_m() const { return depth_abs_m_; }
  double depth_rel() const { return depth_rel_; }
  double crease_rel() const { return crease_rel_; }
  /// Crease rule on the edge (z_b, z_c) with z_a beyond z_b and z_d beyond z_c; false when any has
  /// no surface (the depth rule then decides) or the rule is off. Single precision, as the
  /// labeller's vectorised pass (the same operations, so the same answer).
  bool Creased(float z_a, float z_b, float z_c, float z_d) const {
    if (!HasSurface(z_a) || !HasSurface(z_b) || !HasSurface(z_c) || !HasSurface(z_d)) return false;
    const float bend = std::fabs((z_d - z_c) - (z_b - z_a));
    return bend > crease_rel_f_ * (z_b < z_c ? z_b : z_c);
  }
  float crease_rel_f() const { return crease_rel_f_; }

 private:
  double delta_e_;
  std::int32_t scaled_threshold_;
  double depth_abs_m_;
  double depth_rel_;
  double crease_rel_;
  float crease_rel_f_;
};

enum class SmallRegionPolicy {
  kMergeIntoNeighbour,  ///< step 4 above
  kDrop,                ///< every region below min_region_pixels becomes 0
};

struct RegionLabelerConfig {
  EdgeTolerances edges;
  /// Regions with fewer pixels are small (step 4). ≥ 1; 1 keeps every region.
  int min_region_pixels = 50;
  SmallRegionPolicy small_regions = SmallRegionPolicy::kMergeIntoNeighbour;

  /// Throws std::invalid_argument "RegionLabelerConfig: FIELD must be RULE, got VALUE" (e.g. the
  /// field "edges.delta_e").
  void Validate() const;
};

/// What the last Label call did, for diagnostics and tests.
struct LabelingReport {
  int interior_components = 0;      ///< step 2
  int boundary_pixels = 0;          ///< surface pixels outside the interior (step 1)
  int joined_compatible = 0;        ///< step 3, through non-separating edges
  int joined_depth_compatible = 0;  ///< step 3, through edges that only colour separates
  int joined_nearest = 0;           ///< step 3, to the nearest neighbour in depth and colour
  int left_unlabelled = 0;          ///< surface pixels that no region reached
  int small_regions_merged = 0;     ///< step 4
  int small_regions_dropped = 0;
  int dropped_pixels = 0;  ///< surface pixels of dropped regions
};

/// Labels views; holds scratch buffers so that repeated calls on one image size allocate only
/// per-region bookkeeping. Not thread-safe: one labeler per thread. cv::connectedComponents inside
/// may use OpenCV's thread pool (cv::setNumThreads; the benchmark and docs/design.md §9's target use
/// one thread); the colour conversion and the median are hapnav's own, on the calling thread.
class RegionLabeler {
 public:
  /// Throws std::invalid_argument for an invalid config (RegionLabelerConfig::Validate).
  explicit RegionLabeler(const RegionLabelerConfig& config = {});

  /// Labels a view: `colour` CV_8UC3 (RGB, read as sRGB), `depth_m` CV_32FC1 (z_C in metres,
  /// 0 = no surface), same non-empty size. Writes `out->labels` (reusing its buffer unless another cv::Mat shares
  /// it) and `out->regions`. Throws std::invalid_argument on wrong types or sizes.
  void Label(const cv::Mat& colour, const cv::Mat& depth_m, RegionMap* out);
  RegionMap Label(const cv::Mat& colour, const cv::Mat& depth_m);

  const RegionLabelerConfig& config() const { return config_; }
  const LabelingReport& last_report() const { return report_; }
  /// The last call's interior mask (CV_8UC1, 255 = interior pixel, step 1).
  const cv::Mat& interior_mask() const { return interior_; }

 private:
  struct Box {
    int x0, y0, x1, y1;  // inclusive
  };
  struct BorderEdge {
    int small;
    int other;
    int compatible;        // the edge rule does not separate the two pixels
    int depth_compatible;  // depth does not
  };

  void MarkBoundaries(const cv::Mat& lab, const cv::Mat& depth_m);
  template <int kStage>
  int Propagate(const cv::Mat& lab_image, const cv::Mat& depth_m, cv::Mat& labels);
  void ResolveSmallRegions(const cv::Mat& lab_image, const cv::Mat& depth_m, const cv::Mat& labels, int label_count);

  RegionLabelerConfig config_;
  EdgeTest edge_;
  LabelingReport report_;

  // Scratch, reused between calls.
  cv::Mat lab_, lab_planes_;  // ToEdgeLab8's interleaved and planar outputs
  cv::Mat interior_;
  // Step 3's per-pixel state, written by step 1: bits 0–3 the edges to the left, right, upper and
  // lower neighbour separated by colour or depth (not creases), kSurface, kQueued, and kLabelled
  // (label ≠ 0: the interior, then each pixel step 3 joins to a region). Step 3 reads its
  // neighbours here, a byte each, and a label only for the one it joins.
  static constexpr std::uint8_t kSurface = 16, kQueued = 32, kLabelled = 64;
  cv::Mat state_;
  std::vector<std::int32_t> scaled_;
  std::vector<std::uint8_t> sep_h_, sep_up_, sep_down_, crease_h_, crease_up_, crease_down_, doubt_;
  std::vector<float> surface_z_;  // step 1: four depth rows, NaN where there is no surface
  std::vector<int> pending_, wave_, next_wave_;
  std::vector<std::pair<int, int>> assigned_;
  std::vector<int> area_;
  std::vector<Box> box_;
  std::vector<BorderEdge> border_;
  std::vector<int> parent_, root_of_, large_of_root_, set_area_, final_of_, new_id_;
};

}  // namespace hapnav::perception
