#include "haptics/field_bricks.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hapnav::haptics {
namespace {

constexpr double kSteps = 32767.0;  // largest |int16| used

std::int16_t Round16(double v) { return static_cast<std::int16_t>(std::lround(std::clamp(v, -kSteps, kSteps))); }

int BricksFor(int samples) { return (samples + FieldBricks::kBrick - 1) / FieldBricks::kBrick; }

}  // namespace

double FieldBricks::PhiStepBound(const std::vector<float>& phi_m, double band_m, double h_min_m) {
  // Pack's step is the finest (h_min/2)·2^−k with the stored maximum within kSteps steps, so it is
  // below 2·maximum/kSteps; the maximum over all samples bounds the stored one.
  double phi_max = std::max(h_min_m / 2, band_m);
  for (float value : phi_m) phi_max = std::max(phi_max, std::abs(static_cast<double>(value)));
  return 2.0 * phi_max / kSteps;
}

double FieldBricks::Quantise(double phi_m) const noexcept { return Round16(phi_m / phi_step_) * phi_step_; }

double FieldBricks::CornerMinimum(int i, int j, int k) const noexcept {
  const std::size_t bx = static_cast<std::size_t>(bricks_.x()), bxy = bx * static_cast<std::size_t>(bricks_.y());
  constexpr int kMask = kBrick - 1;
  double least = std::numeric_limits<double>::infinity();
  for (int c = 0; c < 8; ++c) {
    const int x = i + (c & 1), y = j + ((c >> 1) & 1), z = k + ((c >> 2) & 1);
    const std::size_t brick = static_cast<std::size_t>(x / kBrick) + bx * static_cast<std::size_t>(y / kBrick) +
                              bxy * static_cast<std::size_t>(z / kBrick);
    const std::int32_t first = table_[brick];
    const double value =
        first == kAbsent
            ? static_cast<double>(absent_min_m_[brick])
            : pool_[static_cast<std::size_t>(first) +
                    4 * static_cast<std::size_t>((x & kMask) + kBrick * ((y & kMask) + kBrick * (z & kMask)))] *
                  phi_step_;
    least = std::min(least, value);
  }
  return least;
}

FieldBricks FieldBricks::Pack(const Index3& dims, const std::vector<float>& phi_m, const std::vector<float>& gradient_W,
                              double band_m, double h_min_m) {
  FieldBricks out;
  out.dims_ = dims;
  out.bricks_ = Index3(BricksFor(dims.x()), BricksFor(dims.y()), BricksFor(dims.z()));
  const std::size_t nx = static_cast<std::size_t>(dims.x()), nxy = nx * static_cast<std::size_t>(dims.y());
  const std::size_t bx = static_cast<std::size_t>(out.bricks_.x()),
                    bxy = bx * static_cast<std::size_t>(out.bricks_.y());
  out.table_.assign(bxy * static_cast<std::size_t>(out.bricks_.z()), kAbsent);

  // A sample below the band is a corner of the cells around it: keep every brick that holds a
  // sample of those cells (its 3×3×3 neighbourhood).
  std::size_t v = 0;
  for (int k = 0; k < dims.z(); ++k) {
    for (int j = 0; j < dims.y(); ++j) {
      for (int i = 0; i < dims.x(); ++i, ++v) {
        if (!(phi_m[v] < band_m)) continue;
        const int lo[3] = {std::max(i - 1, 0) / kBrick, std::max(j - 1, 0) / kBrick, std::max(k - 1, 0) / kBrick};
        const int hi[3] = {std::min(i + 1, dims.x() - 1) / kBrick, std::min(j + 1, dims.y() - 1) / kBrick,
                           std::min(k + 1, dims.z() - 1) / kBrick};
        for (int c = lo[2]; c <= hi[2]; ++c)
          for (int b = lo[1]; b <= hi[1]; ++b)
            for (int a = lo[0]; a <= hi[0]; ++a) out.table_[a + bx * b + bxy * c] = 0;
      }
    }
  }

  // Steps: the largest stored |φ| and |g| set them.
  // (At least band_m, so that a value clamped to the range stays ≥ band_m.)
  double phi_max = std::max(h_min_m / 2, band_m), g_max = 1e-6;
  auto for_stored = [&](auto&& fn) {
    for (int c = 0; c < out.bricks_.z(); ++c)
      for (int b = 0; b < out.bricks_.y(); ++b)
        for (int a = 0; a < out.bricks_.x(); ++a) {
          const std::size_t brick = a + bx * b + bxy * c;
          if (out.table_[brick] == kAbsent) continue;
          for (int z = 0; z < kBrick; ++z)
            for (int y = 0; y < kBrick; ++y)
              for (int x = 0; x < kBrick; ++x) {
                const int i = a * kBrick + x, j = b * kBrick + y, k = c * kBrick + z;
                const bool inside = i < dims.x() && j < dims.y() && k < dims.z();
                fn(brick, x + kBrick * (y + kBrick * z), inside,
                   inside ? static_cast<std::size_t>(i) + nx * static_cast<std::size_t>(j) +
                                nxy * static_cast<std::size_t>(k)
                          : 0);
              }
        }
  };
  for_stored([&](std::size_t, int, bool inside, std::size_t s) {
    if (!inside) return;
    phi_max = std::max(phi_max, std::abs(static_cast<double>(phi_m[s])));
    for (int a = 0; a < 3; ++a) g_max = std::max(g_max, std::abs(static_cast<double>(gradient_W[3 * s + a])));
  });
  out.phi_step_ = std::ldexp(h_min_m / 2, -static_cast<int>(std::floor(std::log2(kSteps * (h_min_m / 2) / phi_max))));
  while (phi_max > kSteps * out.phi_step_) out.phi_step_ *= 2;  // log2 rounding
  out.gradient_step_ = g_max / kSteps;

  // The least φ of each absent brick: a lower bound for the cells that touch it.
  out.absent_min_m_.assign(out.table_.size(), std::numeric_limits<float>::infinity());
  v = 0;
  for (int k = 0; k < dims.z(); ++k) {
    for (int j = 0; j < dims.y(); ++j) {
      for (int i = 0; i < dims.x(); ++i, ++v) {
        const std::size_t brick = static_cast<std::size_t>(i / kBrick) + bx * static_cast<std::size_t>(j / kBrick) +
                                  bxy * static_cast<std::size_t>(k / kBrick);
        if (out.table_[brick] == kAbsent) out.absent_min_m_[brick] = std::min(out.absent_min_m_[brick], phi_m[v]);
      }
    }
  }

  std::size_t bricks = 0;
  for (std::int32_t& t : out.table_) {
    if (t != kAbsent) t = static_cast<std::int32_t>(4 * kBrickSamples * bricks++);
  }
  out.pool_.assign(4 * kBrickSamples * bricks, 0);  // samples beyond the box are never read
  for_stored([&](std::size_t brick, int local, bool inside, std::size_t s) {
    if (!inside) return;
    std::int16_t* q = out.pool_.data() + out.table_[brick] + 4 * local;
    q[0] = Round16(phi_m[s] / out.phi_step_);
    for (int a = 0; a < 3; ++a) q[1 + a] = Round16(gradient_W[3 * s + a] / out.gradient_step_);
  });
  return out;
}

}  // namespace hapnav::haptics
