#include "perception/region_labeler.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <tuple>

#include <opencv2/imgproc.hpp>

#include "haptics/config_check.h"
#include "perception/vector_clones.h"

namespace hapnav::perception {
namespace {

void CheckImages(const cv::Mat& colour, const cv::Mat& depth_m, const char* who) {
  if (colour.empty()) throw std::invalid_argument(std::string(who) + ": the colour image is empty");
  if (colour.type() != CV_8UC3) {
    throw std::invalid_argument(std::string(who) + ": colour must be CV_8UC3 (RGB8), got type " +
                                std::to_string(colour.type()));
  }
  if (depth_m.type() != CV_32FC1) {
    throw std::invalid_argument(std::string(who) + ": depth must be CV_32FC1 (metres), got type " +
                                std::to_string(depth_m.type()));
  }
  if (depth_m.size() != colour.size()) {
    throw std::invalid_argument(std::string(who) + ": colour is " + std::to_string(colour.cols) + "x" +
                                std::to_string(colour.rows) + " but depth is " + std::to_string(depth_m.cols) + "x" +
                                std::to_string(depth_m.rows));
  }
}

// The per-row kernels below run vectorised (perception/vector_clones.h). The colour rule is exact
// in int32 (perception/lab_colour.h), so both clones give the same answer. Depth is compared in
// single precision: each edge gets sep = 1 where it surely separates and doubt = 1 where single
// precision is too close to call, and EdgeTest (double precision) decides the doubtful ones.

constexpr float kSlack = 1e-5f;

struct KernelParams {
  std::int32_t scaled_threshold;
  float depth_abs_m, depth_rel;
};

// One row of the Lab image as planes L8, a8, b8.
struct LabRow {
  const std::uint8_t* l;
  const std::uint8_t* a;
  const std::uint8_t* b;
};

// Edges (p_i, q_i), i < n: colour from the Lab rows, depth z0[i], z1[i] from SurfaceDepthRow (NaN
// where there is no surface).
HAPNAV_VECTOR_CLONES
void EdgeKernel(const std::uint8_t* __restrict pl, const std::uint8_t* __restrict pa, const std::uint8_t* __restrict pb,
                const std::uint8_t* __restrict ql, const std::uint8_t* __restrict qa, const std::uint8_t* __restrict qb,
                const float* __restrict z0, const float* __restrict z1, int n, KernelParams k,
                std::uint8_t* __restrict sep, std::uint8_t* __restrict doubt) {
  constexpr float kUp = 1.0f + kSlack;
  for (int i = 0; i < n; ++i) {
    // 2601·ΔE² = (20·ΔL8)² + (51·Δa8)² + (51·Δb8)², exact (lab_colour.h); each scaled
    // difference fits 16 bits (|51·255| < 2¹⁵), so GCC multiplies in 16-bit lanes.
    const auto dl = static_cast<std::int16_t>(20 * (static_cast<std::int16_t>(pl[i]) - ql[i]));
    const auto da = static_cast<std::int16_t>(51 * (static_cast<std::int16_t>(pa[i]) - qa[i]));
    const auto db = static_cast<std::int16_t>(51 * (static_cast<std::int16_t>(pb[i]) - qb[i]));
    const std::int32_t scaled = std::int32_t{dl} * dl + std::int32_t{da} * da + std::int32_t{db} * db;
    const bool colour = scaled > k.scaled_threshold;
    const float a = z0[i];
    const float b = z1[i];
    const bool valid = (a == a) & (b == b);
    const float dz = std::fabs(a - b);
    const float tol = k.depth_abs_m + k.depth_rel * std::min(a, b);
    const bool sure = colour | !valid | (dz > tol * kUp);
    const bool maybe = dz * kUp > tol;
    sep[i] = static_cast<std::uint8_t>(sure);
    doubt[i] = static_cast<std::uint8_t>(maybe & !sure);
  }
}

// Crease rule on the edges (b_i, c_i) with outer neighbours a_i, d_i along the edge's direction:
// out[i] = EdgeTest::Creased(a_i, b_i, c_i, d_i), evaluated in the same single-precision
// operations (no fused multiply-add in either clone: GCC's avx2 target does not enable FMA), so
// vectorised and scalar agree bit for bit. Depths from SurfaceDepthRow: a NaN (no surface) makes
// the bend NaN, and a NaN bend is no crease, as EdgeTest::Creased says for a missing surface.
HAPNAV_VECTOR_CLONES
void CreaseKernel(const float* __restrict za, const float* __restrict zb, const float* __restrict zc,
                  const float* __restrict zd, int n, float crease_rel, std::uint8_t* __restrict out) {
  for (int i = 0; i < n; ++i) {
    const float a = za[i], b = zb[i], c = zc[i], d = zd[i];
    const float bend = std::fabs((d - c) - (b - a));
    const float limit = crease_rel * std::min(b, c);
    out[i] = static_cast<std::uint8_t>(bend > limit);
  }
}

// out[x] = z[x] where the pixel has a surface (HasSurface), NaN elsewhere: the kernels then test
// for a surface with one comparison, or not at all where a NaN decides by itself.
HAPNAV_VECTOR_CLONES
void SurfaceDepthRow(const float* __restrict z, int n, float* __restrict out) {
  constexpr float kMax = std::numeric_limits<float>::max();
  const auto nan = std::bit_cast<std::int32_t>(std::numeric_limits<float>::quiet_NaN());
  for (int x = 0; x < n; ++x) {
    const std::int32_t surface = -static_cast<std::int32_t>((z[x] > 0.0f) & (z[x] <= kMax));
    out[x] = std::bit_cast<float>((std::bit_cast<std::int32_t>(z[x]) & surface) | (nan & ~surface));
  }
}

// Runs run(offset, count) over [0, n) in calls whose counts are multiples of 32 (the kernels'
// vectorised loops then leave no scalar tail): [0, ⌊n/32⌋·32), then [n − 32, n), which redoes a
// few elements — harmless, as the kernels write a function of their inputs.
template <typename Run>
void InChunksOf32(int n, Run&& run) {
  const int head = n / 32 * 32;
  if (head == 0) {
    run(0, n);
    return;
  }
  run(0, head);
  if (head < n) run(n - 32, 32);
}

// Decides the doubtful edges exactly. Edge i joins the Lab bytes p + 3i, q + 3i and z0[i], z1[i].
void ResolveDoubts(const std::uint8_t* doubt, int n, const EdgeTest& edge, const std::uint8_t* p, const std::uint8_t* q,
                   const float* z0, const float* z1, std::uint8_t* sep) {
  for (int i = 0; i < n; i += 8) {
    const int end = std::min(n, i + 8);
    if (end - i == 8) {
      std::uint64_t word;
      std::memcpy(&word, doubt + i, 8);
      if (word == 0) continue;
    }
    for (int k = i; k < end; ++k) {
      if (doubt[k]) sep[k] = static_cast<std::uint8_t>(edge.Separated(p + 3 * k, q + 3 * k, z0[k], z1[k]));
    }
  }
}

// Interior mask and step 3's pixel states of one row: a surface and no separating edge. h[x] and
// h[x+1] are the horizontal edges left and right of x (h padded with 0 at both ends), up and down
// the vertical ones, each separated by colour or depth; ch, cup, cdown the same edges' creases.
HAPNAV_VECTOR_CLONES
void MaskRow(const float* __restrict z, const std::uint8_t* __restrict h, const std::uint8_t* __restrict up,
             const std::uint8_t* __restrict down, const std::uint8_t* __restrict ch, const std::uint8_t* __restrict cup,
             const std::uint8_t* __restrict cdown, int n, std::uint8_t* __restrict mask,
             std::uint8_t* __restrict state) {
  for (int x = 0; x < n; ++x) {
    const bool surface = z[x] == z[x];  // SurfaceDepthRow: NaN where there is none
    const bool sep = (h[x] != 0) | (h[x + 1] != 0) | (up[x] != 0) | (down[x] != 0);
    const bool creased = (ch[x] != 0) | (ch[x + 1] != 0) | (cup[x] != 0) | (cdown[x] != 0);
    const bool interior = !(!surface | sep | creased);
    mask[x] = static_cast<std::uint8_t>(interior ? 255 : 0);
    state[x] = static_cast<std::uint8_t>((h[x] != 0) | (h[x + 1] != 0) << 1 | (up[x] != 0) << 2 | (down[x] != 0) << 3 |
                                         surface << 4 | interior << 6);
  }
}

// p / width for 0 ≤ p < 2³¹ by a multiplication and a shift (step 3 finds each pixel's row):
// with l = ⌈log₂ width⌉ and m = ⌈2^(31+l) / width⌉ ≤ 2³², m·width = 2^(31+l) + e with 0 ≤ e <
// width, so p·m / 2^(31+l) = p/width + p·e/(width·2^(31+l)), and the second term is below
// 2⁻ˡ ≤ 1/width: it never reaches the next integer, and the quotient is exact.
class RowOf {
 public:
  explicit RowOf(int width) : shift_(31 + CeilLog2(width)), m_(((std::uint64_t{1} << shift_) + width - 1) / width) {}
  int operator()(int p) const { return static_cast<int>((static_cast<std::uint64_t>(p) * m_) >> shift_); }

 private:
  static int CeilLog2(int v) {
    int l = 0;
    while ((std::int64_t{1} << l) < v) ++l;
    return l;
  }
  int shift_;
  std::uint64_t m_;
};

}  // namespace

void EdgeTolerances::Validate(std::string_view owner, std::string_view prefix) const {
  const haptics::ConfigCheck Require(owner);
  const std::string at(prefix);
  Require(std::isfinite(delta_e) && delta_e >= 0.0 && delta_e <= 400.0, at + "delta_e", "in [0, 400] (CIE76 Delta E)",
          delta_e);
  Require.NonNegative(at + "depth_abs_m", depth_abs_m);
  Require.NonNegative(at + "depth_rel", depth_rel);
  Require(crease_rel > 0.0, at + "crease_rel", "> 0 (inf: no crease rule)", crease_rel);
}

EdgeTest::EdgeTest(const EdgeTolerances& t)
    : delta_e_((t.Validate(), t.delta_e)),
      // 2601·T² ≤ 2601·400² < 2³¹; ScaledDeltaE2 < 2601·ΔE_max² as well, so T = 400 never separates.
      scaled_threshold_(static_cast<std::int32_t>(std::floor(2601.0 * t.delta_e * t.delta_e))),
      depth_abs_m_(t.depth_abs_m),
      depth_rel_(t.depth_rel),
      crease_rel_(t.crease_rel),
      crease_rel_f_(static_cast<float>(t.crease_rel)) {}

void RegionLabelerConfig::Validate() const {
  constexpr haptics::ConfigCheck Require("RegionLabelerConfig");
  edges.Validate(Require.owner(), "edges.");
  Require(min_region_pixels >= 1, "min_region_pixels", ">= 1", min_region_pixels);
  Require(small_regions == SmallRegionPolicy::kMergeIntoNeighbour || small_regions == SmallRegionPolicy::kDrop,
          "small_regions", "kMergeIntoNeighbour or kDrop", static_cast<int>(small_regions));
}

RegionLabeler::RegionLabeler(const RegionLabelerConfig& config)
    : config_((config.Validate(), config)), edge_(config.edges) {}

RegionMap RegionLabeler::Label(const cv::Mat& colour, const cv::Mat& depth_m) {
  RegionMap map;
  Label(colour, depth_m, &map);
  return map;
}

void RegionLabeler::MarkBoundaries(const cv::Mat& lab, const cv::Mat& depth_m) {
  const int width = lab.cols;
  const int height = lab.rows;
  interior_.create(height, width, CV_8UC1);
  const auto n = static_cast<std::size_t>(width);
  sep_h_.assign(n + 1, 0);  // padded: sep_h_[x + 1] is the edge (x, x+1)
  sep_up_.assign(n, 0);
  sep_down_.assign(n, 0);
  crease_h_.assign(n + 1, 0);  // as sep_h_; entries the crease rule skips stay 0
  crease_up_.assign(n, 0);
  crease_down_.assign(n, 0);
  state_.create(height, width, CV_8UC1);
  doubt_.resize(n);
  const KernelParams k{edge_.scaled_threshold(), static_cast<float>(edge_.depth_abs_m()),
                       static_cast<float>(edge_.depth_rel())};
  const float crease_rel = edge_.crease_rel_f();
  const bool crease = std::isfinite(crease_rel);
  auto row = [&](int y) {
    return LabRow{lab_planes_.ptr<std::uint8_t>(y), lab_planes_.ptr<std::uint8_t>(height + y),
                  lab_planes_.ptr<std::uint8_t>(2 * height + y)};
  };

  // Rows y − 1 … y + 2 of the depth as SurfaceDepthRow gives them, in a ring of four.
  surface_z_.resize(4 * n);
  auto zrow = [&](int y) { return surface_z_.data() + static_cast<std::size_t>(y & 3) * n; };
  for (int y = 0; y < std::min(height, 2); ++y) SurfaceDepthRow(depth_m.ptr<float>(y), width, zrow(y));

  for (int y = 0; y < height; ++y) {
    if (y + 2 < height) SurfaceDepthRow(depth_m.ptr<float>(y + 2), width, zrow(y + 2));
    const float* z = zrow(y);
    const std::uint8_t* px = lab.ptr<std::uint8_t>(y);
    const LabRow c = row(y);
    // Horizontal edges (x, x+1) of row y.
    if (width > 1) {
      std::uint8_t* h = sep_h_.data() + 1;
      std::uint8_t* doubt = doubt_.data();
      InChunksOf32(width - 1, [&](int o, int m) {
        EdgeKernel(c.l + o, c.a + o, c.b + o, c.l + 1 + o, c.a + 1 + o, c.b + 1 + o, z + o, z + 1 + o, m, k, h + o,
                   doubt + o);
      });
      ResolveDoubts(doubt, width - 1, edge_, px, px + 3, z, z + 1, h);
      // Creases: edges (x, x+1) for 1 ≤ x ≤ width − 3.
      if (crease && width > 3) {
        InChunksOf32(width - 3, [&](int o, int m) {
          CreaseKernel(z + o, z + 1 + o, z + 2 + o, z + 3 + o, m, crease_rel, crease_h_.data() + 2 + o);
        });
      }
    }
    // Vertical edges (y, y+1); sep_up_ holds those of (y−1, y).
    if (y + 1 < height) {
      const LabRow d = row(y + 1);
      const float* z1 = zrow(y + 1);
      std::uint8_t* down = sep_down_.data();
      std::uint8_t* doubt = doubt_.data();
      InChunksOf32(width, [&](int o, int m) {
        EdgeKernel(c.l + o, c.a + o, c.b + o, d.l + o, d.a + o, d.b + o, z + o, z1 + o, m, k, down + o, doubt + o);
      });
      ResolveDoubts(doubt, width, edge_, px, lab.ptr<std::uint8_t>(y + 1), z, z1, down);
      if (crease && y >= 1 && y + 2 < height) {
        const float* z_up = zrow(y - 1);
        const float* z_down2 = zrow(y + 2);
        std::uint8_t* crease_down = crease_down_.data();
        InChunksOf32(width, [&](int o, int m) {
          CreaseKernel(z_up + o, z + o, z1 + o, z_down2 + o, m, crease_rel, crease_down + o);
        });
      } else {
        std::fill(crease_down_.begin(), crease_down_.end(), std::uint8_t{0});
      }
    } else {
      std::fill(sep_down_.begin(), sep_down_.end(), std::uint8_t{0});
      std::fill(crease_down_.begin(), crease_down_.end(), std::uint8_t{0});
    }
    MaskRow(z, sep_h_.data(), sep_up_.data(), sep_down_.data(), crease_h_.data(), crease_up_.data(),
            crease_down_.data(), width, interior_.ptr<std::uint8_t>(y), state_.ptr<std::uint8_t>(y));
    std::swap(sep_up_, sep_down_);
    std::swap(crease_up_, crease_down_);
  }
}

// One stage of step 3: breadth-first waves from the labelled pixels into pending ones.
// kStage 0: through non-separating edges; 1: through edges depth does not separate; 2: any edge.
// Returns the number of pixels labelled.
//
// A pixel joins in wave t when a neighbour it may join through (the stage's edge test) was
// labelled in wave t − 1, so t is its breadth-first distance from the labelled pixels over such
// edges, and it chooses among exactly those neighbours. Pixels are therefore queued only through
// edges they may join through: every queued pixel joins in its wave (the same waves and choices as
// queueing every unlabelled neighbour, without the entries that would find no neighbour).
template <int kStage>
int RegionLabeler::Propagate(const cv::Mat& lab_image, const cv::Mat& depth_m, cv::Mat& labels) {
  const int width = labels.cols;
  const int height = labels.rows;
  int* lab = labels.ptr<int>(0);
  std::uint8_t* state = state_.ptr<std::uint8_t>(0);
  // Pixels are indices p = y·width + x; rows are addressed by y, found without a division.
  const RowOf row_of(width);
  auto lab_row = [&](int y) { return lab_image.ptr<std::uint8_t>(y); };
  auto z_row = [&](int y) { return depth_m.ptr<float>(y); };

  // The four neighbours of p (left, right, up, down), their colours and depths. One outside the
  // image is replaced by p itself, which is unlabelled while p is a seed or in a wave and labelled
  // when its neighbours are queued, so it is never chosen nor queued.
  struct Around {
    int q[4];
    const std::uint8_t* c[4];
    float z[4];
  };
  auto around = [&](int p) {
    const int y = row_of(p);
    const int x = p - y * width;
    const std::uint8_t* c_p = lab_row(y) + 3 * x;
    const float* z_here = z_row(y);
    const float z_p = z_here[x];
    const bool l = x > 0, r = x + 1 < width, u = y > 0, d = y + 1 < height;
    return Around{
        {l ? p - 1 : p, r ? p + 1 : p, u ? p - width : p, d ? p + width : p},
        {l ? c_p - 3 : c_p, r ? c_p + 3 : c_p, u ? lab_row(y - 1) + 3 * x : c_p, d ? lab_row(y + 1) + 3 * x : c_p},
        {l ? z_here[x - 1] : z_p, r ? z_here[x + 1] : z_p, u ? z_row(y - 1)[x] : z_p, d ? z_row(y + 1)[x] : z_p}};
  };
  // The stage's edge test between p (its state byte, depth z_p) and its neighbour k (depth z_q).
  auto crossable = [&](unsigned state_p, float z_p, int k, float z_q) {
    if constexpr (kStage == 0) {
      return ((state_p >> k) & 1u) == 0;  // step 1's answer without creases (bit k: neighbour k)
    } else if constexpr (kStage == 1) {
      return !edge_.DepthSeparated(z_p, z_q);
    } else {
      return true;
    }
  };
  auto z_of = [&](int p) {
    const int y = row_of(p);
    return z_row(y)[p - y * width];
  };

  // Seeds: pending pixels with a labelled neighbour they may join; pending keeps the unlabelled.
  wave_.clear();
  std::size_t keep = 0;
  for (const int p : pending_) {
    if (state[p] & kLabelled) continue;
    pending_[keep++] = p;
    const Around n = around(p);
    const float z_p = kStage == 1 ? z_of(p) : 0.0f;
    bool seed = false;
    for (int k = 0; k < 4; ++k) seed = seed || ((state[n.q[k]] & kLabelled) && crossable(state[p], z_p, k, n.z[k]));
    if (seed) {
      wave_.push_back(p);
      state[p] |= kQueued;
    }
  }
  pending_.resize(keep);

  int labelled = 0;
  while (!wave_.empty()) {
    assigned_.clear();
    for (const int p : wave_) {
      const Around n = around(p);
      const int y = row_of(p);
      const int x = p - y * width;
      const std::uint8_t* c_p = lab_row(y) + 3 * x;
      const float z_p = z_row(y)[x];
      int best_label = 0;
      if constexpr (kStage < 2) {
        // Nearest in ΔE, compared as the exact integer 2601·ΔE² (< 3.7e8); the first of equal
        // candidates wins.
        std::int32_t best_scaled = std::numeric_limits<std::int32_t>::max();
        int best = -1;
        const unsigned state_p = state[p];
        for (int k = 0; k < 4; ++k) {
          if (!((state[n.q[k]] & kLabelled) && crossable(state_p, z_p, k, n.z[k]))) continue;
          const std::int32_t scaled = ScaledDeltaE2(c_p, n.c[k]);
          if (scaled < best_scaled) {
            best_scaled = scaled;
            best = k;
          }
        }
        if (best >= 0) best_label = lab[n.q[best]];
      } else {
        // Nearest in depth, in units of the depth tolerance, with ΔE breaking ties (its share
        // below 0.35).
        double best_cost = std::numeric_limits<double>::infinity();
        for (int k = 0; k < 4; ++k) {
          const int l = lab[n.q[k]];
          if (l == 0) continue;
          const float z_q = n.z[k];
          const double cost =
              static_cast<double>(ScaledDeltaE2(c_p, n.c[k])) * 1e-9 +
              std::fabs(static_cast<double>(z_p) - z_q) / std::max(edge_.DepthTolerance(std::min(z_p, z_q)), 1e-12);
          if (cost < best_cost) {
            best_cost = cost;
            best_label = l;
          }
        }
      }
      if (best_label != 0) {
        assigned_.emplace_back(p, best_label);
      } else {
        state[p] &= static_cast<std::uint8_t>(~kQueued);  // never: a queued pixel has a neighbour to join
      }
    }

    // Apply the whole wave, and queue the unlabelled neighbours that may join through the edge.
    // A pixel of this wave not applied yet is still queued, so it is not queued again.
    next_wave_.clear();
    for (const auto& [p, l] : assigned_) {
      lab[p] = l;
      const unsigned state_p = (state[p] & ~kQueued) | kLabelled;
      state[p] = static_cast<std::uint8_t>(state_p);
      const int y = row_of(p);
      const int x = p - y * width;
      ++area_[static_cast<std::size_t>(l)];
      Box& box = box_[static_cast<std::size_t>(l)];
      box.x0 = std::min(box.x0, x);
      box.x1 = std::max(box.x1, x);
      box.y0 = std::min(box.y0, y);
      box.y1 = std::max(box.y1, y);
      const Around n = around(p);
      const float z_p = kStage == 1 ? z_row(y)[x] : 0.0f;
      for (int k = 0; k < 4; ++k) {
        const int q = n.q[k];
        if ((state[q] & (kLabelled | kQueued | kSurface)) != kSurface || !crossable(state_p, z_p, k, n.z[k])) continue;
        state[q] |= kQueued;
        next_wave_.push_back(q);
      }
    }
    labelled += static_cast<int>(assigned_.size());
    std::swap(wave_, next_wave_);
  }
  return labelled;
}

void RegionLabeler::ResolveSmallRegions(const cv::Mat& lab_image, const cv::Mat& depth_m, const cv::Mat& labels,
                                        int label_count) {
  const auto n = static_cast<std::size_t>(label_count);  // labels 1..n-1
  const int min_pixels = config_.min_region_pixels;
  final_of_.resize(n);
  final_of_[0] = 0;
  bool any_small = false;
  for (std::size_t l = 1; l < n; ++l) {
    final_of_[l] = static_cast<int>(l);
    any_small = any_small || area_[l] < min_pixels;
  }
  if (!any_small) return;

  auto is_small = [&](int l) { return area_[static_cast<std::size_t>(l)] < min_pixels; };
  if (config_.small_regions == SmallRegionPolicy::kDrop) {
    for (std::size_t l = 1; l < n; ++l) {
      if (!is_small(static_cast<int>(l))) continue;
      final_of_[l] = 0;
      ++report_.small_regions_dropped;
      report_.dropped_pixels += area_[l];
    }
    return;
  }

  // Border edges of every small region with its labelled 4-neighbours, searched in its box.
  const int width = labels.cols;
  const int height = labels.rows;
  border_.clear();
  for (std::size_t l = 1; l < n; ++l) {
    if (!is_small(static_cast<int>(l))) continue;
    const Box& box = box_[l];
    for (int y = box.y0; y <= box.y1; ++y) {
      const int* row = labels.ptr<int>(y);
      const float* z = depth_m.ptr<float>(y);
      const std::uint8_t* c = lab_image.ptr<std::uint8_t>(y);
      for (int x = box.x0; x <= box.x1; ++x) {
        if (row[x] != static_cast<int>(l)) continue;
        auto edge_to = [&](int other, float z_other, const std::uint8_t* c_other) {
          if (other == 0 || other == static_cast<int>(l)) return;
          const bool depth_ok = !edge_.DepthSeparated(z[x], z_other);
          const bool colour_ok = !edge_.ColourSeparated(c + 3 * x, c_other);
          border_.push_back({static_cast<int>(l), other, depth_ok && colour_ok ? 1 : 0, depth_ok ? 1 : 0});
        };
        if (x > 0) edge_to(row[x - 1], z[x - 1], c + 3 * (x - 1));
        if (x + 1 < width) edge_to(row[x + 1], z[x + 1], c + 3 * (x + 1));
        if (y > 0) {
          edge_to(labels.ptr<int>(y - 1)[x], depth_m.ptr<float>(y - 1)[x], lab_image.ptr<std::uint8_t>(y - 1) + 3 * x);
        }
        if (y + 1 < height) {
          edge_to(labels.ptr<int>(y + 1)[x], depth_m.ptr<float>(y + 1)[x], lab_image.ptr<std::uint8_t>(y + 1) + 3 * x);
        }
      }
    }
  }
  std::sort(border_.begin(), border_.end(), [](const BorderEdge& a, const BorderEdge& b) {
    return a.small != b.small ? a.small < b.small : a.other < b.other;
  });

  // Each small region picks one neighbour: one it shares border with that the edge rule does not
  // separate (a piece of the same tissue, cut off by noise or a highlight) before one it does not,
  // then large before small, then most such border, then most depth-compatible border, then most
  // border, then the lower id. Union-find over these choices.
  parent_.resize(n);
  for (std::size_t l = 0; l < n; ++l) parent_[l] = static_cast<int>(l);
  auto find = [&](int l) {
    while (parent_[static_cast<std::size_t>(l)] != l) {
      parent_[static_cast<std::size_t>(l)] = parent_[static_cast<std::size_t>(parent_[static_cast<std::size_t>(l)])];
      l = parent_[static_cast<std::size_t>(l)];
    }
    return l;
  };
  for (std::size_t i = 0; i < border_.size();) {
    const int small = border_[i].small;
    int best = 0;
    bool best_large = false;
    int best_same = -1;
    int best_compatible = -1;
    int best_total = -1;
    while (i < border_.size() && border_[i].small == small) {
      const int other = border_[i].other;
      int same = 0;
      int compatible = 0;
      int total = 0;
      for (; i < border_.size() && border_[i].small == small && border_[i].other == other; ++i) {
        same += border_[i].compatible;
        compatible += border_[i].depth_compatible;
        ++total;
      }
      const bool large = !is_small(other);
      // Lexicographic: (shares unseparated border, large, unseparated border, depth-compatible
      // border, border).
      const auto key = std::make_tuple(same > 0, large, same, compatible, total);
      const auto best_key = std::make_tuple(best_same > 0, best_large, best_same, best_compatible, best_total);
      const bool better = best == 0 || key > best_key;
      if (better) {
        best = other;
        best_large = large;
        best_same = same;
        best_compatible = compatible;
        best_total = total;
      }
    }
    const int a = find(small);
    const int b = find(best);
    if (a != b) parent_[static_cast<std::size_t>(a)] = b;
  }

  // A set holds at most one large region (each small region chose one neighbour, large ones none):
  // every member goes to it; a set without one stays a region if big enough together.
  root_of_.assign(n, 0);
  large_of_root_.assign(n, 0);
  set_area_.assign(n, 0);
  for (std::size_t l = 1; l < n; ++l) {
    const int root = find(static_cast<int>(l));
    root_of_[l] = root;
    set_area_[static_cast<std::size_t>(root)] += area_[l];
    if (!is_small(static_cast<int>(l))) large_of_root_[static_cast<std::size_t>(root)] = static_cast<int>(l);
  }
  for (std::size_t l = 1; l < n; ++l) {
    if (!is_small(static_cast<int>(l))) continue;
    const auto root = static_cast<std::size_t>(root_of_[l]);
    if (large_of_root_[root] != 0) {
      final_of_[l] = large_of_root_[root];
      ++report_.small_regions_merged;
    } else if (set_area_[root] >= min_pixels) {
      final_of_[l] = static_cast<int>(root);
      if (root != l) ++report_.small_regions_merged;
    } else {
      final_of_[l] = 0;
      ++report_.small_regions_dropped;
      report_.dropped_pixels += area_[l];
    }
  }
}

void RegionLabeler::Label(const cv::Mat& colour, const cv::Mat& depth_m, RegionMap* out) {
  if (out == nullptr) throw std::invalid_argument("RegionLabeler::Label: out is null");
  CheckImages(colour, depth_m, "RegionLabeler::Label");
  report_ = LabelingReport{};
  const int width = colour.cols;
  const int height = colour.rows;

  // Step 1, on the view's CIELAB.
  ToEdgeLab8(colour, lab_, lab_planes_);
  MarkBoundaries(lab_, depth_m);

  // Step 2. A labels buffer shared with another cv::Mat is not written into. Plain
  // connectedComponents: its WithStats variant spends several times the labelling itself on
  // statistics (centroids in double for every pixel); the run-length pass below gathers the two
  // that step 4 needs, and the unlabelled surface pixels for step 3, in one sweep.
  cv::Mat& labels = out->labels;
  if (labels.u != nullptr && labels.u->refcount > 1) labels.release();
  // Grana's block-based BBDT: 15 % faster here than OpenCV's default for 8-connectivity
  // (Spaghetti), and the same labels (identical on 300 random masks of 1×1 to 700×500).
  const int label_count = cv::connectedComponents(interior_, labels, 8, CV_32S, cv::CCL_BBDT);
  if (!labels.isContinuous()) labels = labels.clone();
  report_.interior_components = label_count - 1;
  const auto n = static_cast<std::size_t>(label_count);
  area_.assign(n, 0);
  box_.assign(n, Box{width, height, -1, -1});
  pending_.clear();
  for (int y = 0; y < height; ++y) {
    const int* row = labels.ptr<int>(y);
    const float* z = depth_m.ptr<float>(y);
    for (int x = 0; x < width;) {
      const int l = row[x];
      const int start = x;
      x = LabelRunEnd(row, x, width);
      if (l == 0) {
        for (int k = start; k < x; ++k) {
          if (HasSurface(z[k])) pending_.push_back(y * width + k);
        }
        continue;
      }
      const auto i = static_cast<std::size_t>(l);
      area_[i] += x - start;
      Box& box = box_[i];
      box.x0 = std::min(box.x0, start);
      box.x1 = std::max(box.x1, x - 1);
      box.y0 = std::min(box.y0, y);
      box.y1 = y;
    }
  }

  report_.boundary_pixels = static_cast<int>(pending_.size());
  if (label_count > 1) {
    report_.joined_compatible = Propagate<0>(lab_, depth_m, labels);
    report_.joined_depth_compatible = Propagate<1>(lab_, depth_m, labels);
    report_.joined_nearest = Propagate<2>(lab_, depth_m, labels);
  }
  report_.left_unlabelled =
      report_.boundary_pixels - report_.joined_compatible - report_.joined_depth_compatible - report_.joined_nearest;

  // Step 4.
  ResolveSmallRegions(lab_, depth_m, labels, label_count);

  // Step 5: ids in raster order of each final region's first pixel, one look-up per run.
  new_id_.assign(n, 0);
  int next_id = 0;
  for (int y = 0; y < height; ++y) {
    int* row = labels.ptr<int>(y);
    for (int x = 0; x < width;) {
      const int l = row[x];
      const int start = x;
      x = LabelRunEnd(row, x, width);
      if (l == 0) continue;
      int id = 0;
      const int f = final_of_[static_cast<std::size_t>(l)];
      if (f != 0) {
        int& assigned = new_id_[static_cast<std::size_t>(f)];
        if (assigned == 0) assigned = ++next_id;
        id = assigned;
      }
      if (id != l) std::fill(row + start, row + x, id);
    }
  }
  out->regions = ComputeRegionStats(labels, colour, depth_m);
}

}  // namespace hapnav::perception
