#pragma once
// What hapnav will allocate, estimated before it allocates, and the budget it must stay within
// (docs/scenarios.md "Memory budget"). Small inputs can ask for a lot: a 1 KB NRRD header can
// claim 17 GB of voxels, a mesh in millimetres read as metres a 10⁹-voxel field, a camera view
// gigabytes of images (a run's per-tick table is streamed to disk, not held: sim/scenario/scenario_runner.h). Every
// command that loads such an input checks its estimate here first — `check` the same as `run` — and refuses past the
// budget with the estimate in the message, so a mistake is a one-line refusal (exit status 2) instead of a machine
// that swaps.
//
// The estimates count the large buffers (voxels, samples, per-tick records, satellites) with
// their element sizes; they are upper bounds of the peak to within the small fixed overhead.
// Units: bytes (double: an estimate may exceed 2⁶⁴ before it is refused).

#include <optional>
#include <string>

namespace hapnav::sim {

/// The default budget, GiB. Sized for a research workstation of 16–32 GB (24 GB typical): the
/// bundled scenarios need < 0.3 GB and a 512³ int32 segmentation with its fields ~ 2 GB, so 4 GiB
/// admits every real input hapnav serves, leaves room for 3D Slicer with the same volume open and
/// for a few runs side by side, and is refused long before the machine swaps. `--memory-budget`
/// raises it.
inline constexpr double kDefaultMemoryBudgetGiB = 4.0;
inline constexpr double kBytesPerGiB = 1024.0 * 1024.0 * 1024.0;

/// The budget of this process, bytes (kDefaultMemoryBudgetGiB unless SetMemoryBudgetGiB was called).
double MemoryBudgetBytes();
/// Sets the budget (main, from `--memory-budget`). Throws std::invalid_argument unless `gib` is
/// finite and > 0.
void SetMemoryBudgetGiB(double gib);

/// Loading a label volume of `voxels` voxels stored with `component_bytes` per voxel: the file's
/// buffer, the int32 labels and the int32 object ids of its connected objects.
double LabelVolumeBytes(double voxels, double component_bytes);
/// A distance field built from a closed mesh on `voxels` lattice voxels: the int32 label
/// volume, the byte mask, the distance transform's doubles and the field's {φ, ∇φ} floats.
double MeshFieldBytes(double voxels);
/// The per-tick table a held run keeps (sim/scenario/scenario_runner.h RunScenario without a sink:
/// TickRecord and one ForceResult per model per tick), with `joints` joint positions and `tissues`
/// depths per tick. A streamed run (`hapnav run`, `compare`) holds none: its ticks go to disk.
double RunTableBytes(double ticks, double joints, double tissues, double models);
/// The satellites of a haptics layout: the layout, and each force model's per-satellite state.
double SatelliteBytes(double satellites, double models);
/// One force-curve sample (sim/curve/curve_runner.h: a pose, its tool distance and per model a
/// ForceResult), times `samples`.
double CurveSampleBytes(double samples, double models);
/// An image of width × height pixels decoded with `channels` bytes per pixel, and the colour
/// conversion and labelling buffers `hapnav label` makes from it (~ 4 such images).
double DecodedImageBytes(double width, double height, double channels);

/// Empty when `bytes` fits the budget; else the reason, one line: "<what> would need about
/// X GiB, more than the memory budget of Y GiB (raise it with `hapnav --memory-budget GIB`)".
std::optional<std::string> OverMemoryBudget(double bytes, const std::string& what);

/// "1.23 GiB", "456 MiB": a byte count for messages.
std::string FormatBytes(double bytes);

}  // namespace hapnav::sim
