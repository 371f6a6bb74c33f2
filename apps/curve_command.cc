#include "apps/curve_command.h"

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "apps/command_output.h"
#include "apps/option_parsing.h"
#include "apps/usage_error.h"
#include "sim/common/staged_output.h"
#include "sim/curve/curve_report.h"
#include "sim/curve/curve_runner.h"
#include "sim/scenario/scenario_limits.h"

namespace hapnav::apps {
namespace {

using haptics::ForceModelKind;

struct CurveFlags {
  std::string region = "cylinder";
  double voxel_size = 0.25e-3;
  int smoothing = haptics::kDefaultFieldSmoothingPasses;
  std::string tool = "cylinder";
  double tool_radius = 1e-3;
  double tool_length = 10e-3;
  std::string layout = "cube26";
  int satellites = 26;
  bool satellites_given = false;
  int rings = 3;
  int per_ring = 8;
  double aura = 2e-3;
  double margin = 0.0;
  double pointshell_spacing = 0.0;
  double stiffness = haptics::MappingFunction::kPaperStiffness_N_per_m;
  double saturation = 0.0;
  std::string mapping_table;
  std::string models = "all";
  std::string start, end, path, axis;
  double speed = 5e-3;
  double rate = 1000.0;
  std::string out = "out/curve";
  bool no_plot = false;
};

sim::CurveConfig ToConfig(const CurveFlags& f) {
  sim::CurveConfig c;
  const auto region = haptics::ParseRegionShape(f.region);
  if (!region)
    throw UsageError("--region: unknown region '" + f.region + "' (plane, sphere, cylinder, corner, gap, oblique)");
  c.region = *region;
  RequireNonNegative("--voxel-size", f.voxel_size);
  c.voxel_size_m = f.voxel_size;
  RequireAtLeast("--smoothing", f.smoothing, 0);
  if (f.smoothing > haptics::kMaxFieldSmoothingPasses) {
    throw UsageError("--smoothing: " + std::to_string(f.smoothing) + " passes is more than the " +
                     std::to_string(haptics::kMaxFieldSmoothingPasses) + " hapnav accepts");
  }
  c.smoothing_passes = f.smoothing;
  RequireNonNegative("--pointshell-spacing", f.pointshell_spacing);
  c.haptics.pointshell_spacing_m = f.pointshell_spacing > 0.0 ? f.pointshell_spacing
                                   : f.voxel_size > 0.0       ? f.voxel_size
                                                              : haptics::kDefaultPointShellSpacing_m;

  if (f.tool == "cylinder") {
    c.haptics.tool.kind = haptics::ToolShapeKind::kCylinder;
  } else if (f.tool == "capsule") {
    c.haptics.tool.kind = haptics::ToolShapeKind::kCapsule;
  } else {
    throw UsageError("--tool: unknown tool shape '" + f.tool + "' (cylinder, capsule)");
  }
  // The scenario's ranges for tool.radius and tool.length (sim/scenario/scenario_limits.h).
  if (!(f.tool_radius >= sim::kMinToolRadiusM && f.tool_radius <= sim::kMaxToolRadiusM)) {
    throw UsageError(fmt::format("--tool-radius: must lie in [{:g}, {:g}] m; got {:g}", sim::kMinToolRadiusM,
                                 sim::kMaxToolRadiusM, f.tool_radius));
  }
  if (!(f.tool_length >= sim::kMinToolLengthM && f.tool_length <= sim::kMaxToolLengthM)) {
    throw UsageError(fmt::format("--tool-length: must lie in [{:g}, {:g}] m; got {:g}", sim::kMinToolLengthM,
                                 sim::kMaxToolLengthM, f.tool_length));
  }
  c.haptics.tool.radius_m = f.tool_radius;
  c.haptics.tool.length_m = f.tool_length;
  if (c.haptics.tool.kind == haptics::ToolShapeKind::kCapsule && f.tool_length < 2 * f.tool_radius) {
    throw UsageError(fmt::format("--tool-length: a capsule needs at least twice its radius ({} m), got {}",
                                 2 * f.tool_radius, f.tool_length));
  }

  const auto layout = haptics::ParseLayoutKind(f.layout);
  if (!layout) throw UsageError("--layout: unknown layout '" + f.layout + "' (cube26, rings, fibonacci, surface, tip)");
  c.haptics.layout.kind = *layout;
  if (f.satellites_given) {
    if (*layout != haptics::LayoutKind::kFibonacci && *layout != haptics::LayoutKind::kSurface) {
      throw UsageError(
          fmt::format("--satellites: the {} layout has a fixed number of points; use --layout fibonacci "
                      "(or --rings/--per-ring for rings), got {}",
                      f.layout, f.satellites));
    }
    RequireAtLeast("--satellites", f.satellites, 1);
    c.haptics.layout.count = f.satellites;
  }
  RequireAtLeast("--rings", f.rings, 1);
  RequireAtLeast("--per-ring", f.per_ring, 1);
  c.haptics.layout.rings = f.rings;
  c.haptics.layout.per_ring = f.per_ring;
  RequireNonNegative("--aura", f.aura);
  RequireNonNegative("--margin", f.margin);
  c.haptics.layout.aura_m = f.aura;
  c.haptics.margin_m = f.margin;

  RequirePositive("--stiffness", f.stiffness);
  try {
    if (!f.mapping_table.empty()) {
      c.haptics.mapping = haptics::MappingFunction::Table(ParsePairs("--mapping-table", f.mapping_table));
    } else if (f.saturation != 0.0) {
      RequirePositive("--saturation", f.saturation);
      c.haptics.mapping = haptics::MappingFunction::SaturatingLinear(f.stiffness, f.saturation);
    } else {
      c.haptics.mapping = haptics::MappingFunction::Linear(f.stiffness);
    }
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--mapping-table: ") + e.what());
  }

  if (f.models != "all") {
    for (const std::string& name : SplitList(f.models)) {
      const auto kind = haptics::ParseForceModelKind(name);
      if (!kind) {
        throw UsageError("--models: unknown model '" + name + "' (" + haptics::ForceModelNames() + ", or all)");
      }
      c.models.push_back(*kind);
    }
  }

  if (!f.path.empty() && (!f.start.empty() || !f.end.empty())) {
    throw UsageError("--path: give either --path or --start/--end, not both");
  }
  if (!f.path.empty()) {
    c.path_W = ParsePoints("--path", f.path);
    if (c.path_W.size() < 2) throw UsageError("--path: needs at least 2 points, got '" + f.path + "'");
  } else if (!f.start.empty() || !f.end.empty()) {
    if (f.start.empty() || f.end.empty()) throw UsageError("--start/--end: give both");
    c.path_W = {ParseVec3("--start", f.start), ParseVec3("--end", f.end)};
  }
  if (c.path_W.size() >= 2 && (c.path_W.front() - c.path_W.back()).norm() == 0.0 && c.path_W.size() == 2) {
    throw UsageError("--end: the path has zero length");
  }
  if (!f.axis.empty()) {
    c.tool_axis_W = ParseVec3("--axis", f.axis);
    if (c.tool_axis_W.norm() == 0.0) throw UsageError("--axis: must be a non-zero direction, got '" + f.axis + "'");
  }
  RequirePositive("--speed", f.speed);
  RequirePositive("--rate", f.rate);
  c.speed_m_per_s = f.speed;
  c.rate_hz = f.rate;
  const double shell_points = std::ceil(haptics::AuraProfile(c.haptics.tool, 0.0).area() /
                                        (c.haptics.pointshell_spacing_m * c.haptics.pointshell_spacing_m));
  if (!(shell_points <= haptics::kMaxPointShellPoints)) {
    throw UsageError(
        fmt::format("--pointshell-spacing: {} m gives {} points on this tool, more than the {} hapnav "
                    "accepts; use a coarser spacing",
                    c.haptics.pointshell_spacing_m, shell_points, haptics::kMaxPointShellPoints));
  }
  return c;
}

void PrintSummary(const sim::CurveConfig& c, const sim::CurveResult& r, std::ostream& out) {
  out << fmt::format("region {} ({}), {} samples at {} Hz\n", haptics::ToString(c.region),
                     c.voxel_size_m > 0 ? fmt::format("voxelised at {} mm: {} objects, {} voxels", c.voxel_size_m * 1e3,
                                                      r.region_objects, r.region_voxels)
                                        : std::string("analytic"),
                     r.t_s.size(), c.rate_hz);
  out << fmt::format("{:<15} {:>8} {:>9} {:>11} {:>12} {:>8} {:>10} {:>10}\n", "model", "peak N", "onset mm",
                     "jump N/mm", "jitter °/mm", "ripple", "count spr", "shape spr");
  for (const sim::ModelTrace& m : r.models) {
    const auto& rm = m.run_metrics;
    out << fmt::format("{:<15} {:>8.4f} {:>9} {:>11.4f} {:>12.3f} {:>8.4f} {:>10.3f} {:>10.3f}\n",
                       haptics::ToString(m.kind), rm.peak_N, rm.onset_mm ? fmt::format("{:.3f}", *rm.onset_mm) : "none",
                       rm.jump_N_per_mm, rm.jitter_deg_per_mm, m.ripple, m.count_spread.value, m.shape_spread.value);
  }
}

int RunCurveCommand(const CurveFlags& flags) {
  const sim::CurveConfig config = ToConfig(flags);
  const std::unique_ptr<sim::StagedOutput> output =
      OpenOutputDir(flags.out, {"forces.csv", "metrics.csv", "forces.png"});
  sim::CurveResult result;
  try {
    result = sim::RunCurve(config);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  sim::WriteForcesCsv(result, output->Open("forces.csv"));
  sim::WriteMetricsCsv(result, output->Open("metrics.csv"));
  output->Close("metrics.csv");
  PrintSummary(config, result, std::cout);
  const PlotOutcome plotted = flags.no_plot ? PlotOutcome::kNotAsked : PlotForces("curve", *output, "forces.csv");
  output->Commit();
  std::vector<std::string> written = {"forces.csv", "metrics.csv"};
  if (plotted == PlotOutcome::kDrawn) written.push_back("forces.png");
  PrintWritten(*output, written);
  return plotted == PlotOutcome::kFailed ? 1 : 0;
}

}  // namespace

void AddCurveCommand(CLI::App& app, int* exit_code) {
  auto flags = std::make_shared<CurveFlags>();
  CLI::App* cmd = app.add_subcommand(
      "curve",
      "Compare force models on one approach (the paper's Fig. 6). Moves the tool along a straight line or "
      "polyline at constant speed, samples it at --rate, evaluates every selected model on the same samples "
      "and writes OUT/forces.csv, OUT/metrics.csv and OUT/forces.png. All lengths in metres, forces in "
      "newtons (SI). The defaults are the paper's setting: a cylinder tool of radius 1 mm, 26 satellites "
      "(cube26), k = 350 N/m, a head-on approach to a voxelised 1 mm-radius nerve, all models.");
  cmd->add_option("--region", flags->region,
                  "plane | sphere | cylinder (1 mm nerve) | corner (concave 90°) | gap "
                  "(two parallel nerves) | oblique (off-grid wall)")
      ->capture_default_str();
  cmd->add_option("--voxel-size", flags->voxel_size, "voxel size of the voxelised region (m); 0 = exact analytic field")
      ->capture_default_str();
  cmd->add_option("--smoothing", flags->smoothing,
                  "[1 2 1] smoothing passes on the voxel fields' φ (0-8; a sample keeps the lower of its exact and "
                  "smoothed values)")
      ->capture_default_str();
  cmd->add_option("--tool", flags->tool, "tool shape: cylinder | capsule")->capture_default_str();
  cmd->add_option("--tool-radius", flags->tool_radius, "tool radius r (m)")->capture_default_str();
  cmd->add_option("--tool-length", flags->tool_length, "tool length along its axis (m)")->capture_default_str();
  cmd->add_option("--layout", flags->layout, "satellite layout: cube26 | rings | fibonacci | surface | tip")
      ->capture_default_str();
  CLI::Option* satellites =
      cmd->add_option("--satellites", flags->satellites, "number of satellites N (fibonacci and surface layouts)")
          ->capture_default_str();
  cmd->add_option("--rings", flags->rings, "rings layout: rings along the side")->capture_default_str();
  cmd->add_option("--per-ring", flags->per_ring, "rings layout: points per ring")->capture_default_str();
  cmd->add_option("--aura", flags->aura, "aura offset δ of the satellites from the tool surface (m)")
      ->capture_default_str();
  cmd->add_option("--margin", flags->margin, "field margin m (m): force starts when φ < m")->capture_default_str();
  cmd->add_option("--pointshell-spacing", flags->pointshell_spacing,
                  "spacing of the surface models' point shell (m), a point per spacing² of tool surface; 0 = the "
                  "voxel size (0.25 mm on the exact field)")
      ->capture_default_str();
  cmd->add_option("--stiffness", flags->stiffness,
                  "slope k of the linear mapping function (N/m); the paper's "
                  "y = 0.35 x [N, mm] is 350")
      ->capture_default_str();
  cmd->add_option("--saturation", flags->saturation, "saturate each satellite force at this many N");
  cmd->add_option("--mapping-table", flags->mapping_table, "piecewise-linear mapping 'x:f,x:f,...' (m:N)");
  cmd->add_option("--models", flags->models, "comma-separated list of " + haptics::ForceModelNames() + ", or all")
      ->capture_default_str();
  cmd->add_option("--start", flags->start, "tool-tip start 'x,y,z' (m); default: the region's approach");
  cmd->add_option("--end", flags->end, "tool-tip end 'x,y,z' (m)");
  cmd->add_option("--path", flags->path, "polyline of tool-tip points 'x,y,z;x,y,z;...' (m)");
  cmd->add_option("--axis", flags->axis,
                  "tool shaft direction 'x,y,z' (the tip points the other way); default: "
                  "the region's normal");
  cmd->add_option("--speed", flags->speed, "tool speed along the path (m/s)")->capture_default_str();
  cmd->add_option("--rate", flags->rate, "sample rate (Hz)")->capture_default_str();
  cmd->add_option("--out", flags->out, "output directory (created if missing)")->capture_default_str();
  cmd->add_flag("--no-plot", flags->no_plot, "write the CSV files only (an earlier forces.png is removed)");
  cmd->callback([flags, exit_code, satellites] {
    flags->satellites_given = satellites->count() > 0;
    *exit_code = RunCurveCommand(*flags);
  });
}

}  // namespace hapnav::apps
