#include "sim/common/memory_budget.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace hapnav::sim {
namespace {

double g_budget_bytes = kDefaultMemoryBudgetGiB * kBytesPerGiB;

// Element sizes of the buffers the estimates count.
constexpr double kInt32 = 4.0;
// A mesh field's peak per lattice voxel: int32 labels (4) and the byte inside-mask (1) of the
// voxelised mesh, the field's byte mask (1), the distance transform's squared distances (double,
// 8) inside and outside (16), and the build's float φ and world gradient over the whole box (16)
// with the exact-φ copy smoothing keeps (4), before the field keeps its narrow band (8 B a sample,
// VoxelDistanceField::kBytesPerSample, counted apart).
constexpr double kMeshFieldBytesPerVoxel = 4 + 1 + 1 + 16 + 16 + 4;
// One tick of a held run: TickRecord (t, target, tip, R_WT, errors, two vector headers: ~200
// bytes, and a heap block of 16 bytes' overhead per vector) plus per model one ForceResult (~136
// bytes), and 136 bytes of margin (the RunSample per tick the metrics once needed).
constexpr double kTickFixedBytes = 200 + 2 * 16 + 136;
constexpr double kForceResultBytes = 136;
// Per satellite: the layout's Satellite (3 Vec3, 72 bytes) and, per force model, its state,
// readings, stalk march and culling scratch (measured: `hapnav curve --layout fibonacci
// --satellites 100000` with its eight models peaks at 443 MB resident, 380 MB above the 1-point
// run: ~ 480 bytes per satellite per model; rounded up).
constexpr double kLayoutBytesPerSatellite = 72;
constexpr double kModelBytesPerSatellite = 640;
// One curve sample: its pose and distance (~ 200 bytes) and per model a ForceResult.
constexpr double kCurveSampleFixedBytes = 200;
// `hapnav label`: the decoded BGR image, its RGB copy, the float depth (4 bytes per pixel), the
// int32 labels and the two colour-coded output images: ~ 4 + 4 + 3 + 3 bytes per pixel beyond
// the decoded channels, rounded up to 4 images of 4 bytes.
constexpr double kLabelBytesPerPixel = 16;

}  // namespace

double MemoryBudgetBytes() { return g_budget_bytes; }

void SetMemoryBudgetGiB(double gib) {
  if (!std::isfinite(gib) || !(gib > 0.0)) {
    throw std::invalid_argument(fmt::format("the memory budget must be a positive number of GiB, got {}", gib));
  }
  g_budget_bytes = gib * kBytesPerGiB;
}

double LabelVolumeBytes(double voxels, double component_bytes) { return voxels * (component_bytes + 2 * kInt32); }

double MeshFieldBytes(double voxels) { return voxels * kMeshFieldBytesPerVoxel; }

double RunTableBytes(double ticks, double joints, double tissues, double models) {
  return ticks * (kTickFixedBytes + 8.0 * (joints + tissues) + models * kForceResultBytes);
}

double SatelliteBytes(double satellites, double models) {
  return satellites * (kLayoutBytesPerSatellite + models * kModelBytesPerSatellite);
}

double CurveSampleBytes(double samples, double models) {
  return samples * (kCurveSampleFixedBytes + models * kForceResultBytes);
}

double DecodedImageBytes(double width, double height, double channels) {
  return width * height * (channels + kLabelBytesPerPixel);
}

std::string FormatBytes(double bytes) {
  if (!(bytes < 1e30)) return "more than 10^30 bytes";
  if (bytes >= 1000 * kBytesPerGiB) return fmt::format("{:.0f} GiB", bytes / kBytesPerGiB);
  if (bytes >= kBytesPerGiB) return fmt::format("{:.3g} GiB", bytes / kBytesPerGiB);
  return fmt::format("{:.3g} MiB", bytes / (1024.0 * 1024.0));
}

std::optional<std::string> OverMemoryBudget(double bytes, const std::string& what) {
  if (bytes <= g_budget_bytes) return std::nullopt;  // NaN is refused too
  return fmt::format(
      "{} would need about {}, more than the memory budget of {} (raise it with `hapnav "
      "--memory-budget GIB`)",
      what, FormatBytes(bytes), FormatBytes(g_budget_bytes));
}

}  // namespace hapnav::sim
