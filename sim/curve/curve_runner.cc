#include "sim/curve/curve_runner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "haptics/config_check.h"
#include "haptics/satellite_layout.h"
#include "haptics/stability_probes.h"
#include "haptics/tool_surface_distance.h"
#include "sim/common/memory_budget.h"

namespace hapnav::sim {

using haptics::ForceModelKind;
using haptics::Pose;
using haptics::RegionShape;
using haptics::Vec3;

namespace {

constexpr double mm = 1e-3;

// Samples a polyline at constant speed; the last sample is the polyline's end.
std::vector<Vec3> SamplePath(const std::vector<Vec3>& path, double step_m) {
  std::vector<Vec3> out{path.front()};
  double carry = 0.0;  // distance already travelled into the current segment
  for (std::size_t s = 1; s < path.size(); ++s) {
    const Vec3 a = path[s - 1];
    const Vec3 d = path[s] - a;
    const double len = d.norm();
    if (len == 0.0) continue;
    double at = step_m - carry;
    while (at <= len + 1e-15) {
      out.push_back(a + d * (at / len));
      at += step_m;
    }
    carry = len - (at - step_m);
  }
  if ((out.back() - path.back()).norm() > 1e-12) out.push_back(path.back());
  return out;
}

}  // namespace

std::vector<Vec3> DefaultPath(RegionShape region, const haptics::ToolShape& tool) {
  switch (region) {
    case RegionShape::kPlane:
    case RegionShape::kSphere:
    case RegionShape::kCylinder:
      return {Vec3(0, 0, 6 * mm), Vec3(0, 0, -0.5 * mm)};
    case RegionShape::kCorner:
      return {Vec3(tool.radius_m + 6 * mm, 0, 6 * mm), Vec3(tool.radius_m - 0.5 * mm, 0, -0.5 * mm)};
    case RegionShape::kGap:
      return {Vec3(0, 0, 6 * mm), Vec3(0, 0, -1 * mm)};
    case RegionShape::kOblique: {
      const Vec3 n = haptics::ObliqueWallNormal();
      return {6 * mm * n, -0.5 * mm * n};
    }
  }
  return {};
}

Vec3 DefaultToolAxis(RegionShape region) {
  return region == RegionShape::kOblique ? haptics::ObliqueWallNormal() : Vec3::UnitZ();
}

void CurveConfig::Validate() const {
  constexpr haptics::ConfigCheck Require("CurveConfig");
  Require(std::isfinite(voxel_size_m) && voxel_size_m >= 0.0, "voxel_size_m", ">= 0 (0 = analytic)", voxel_size_m);
  Require(smoothing_passes >= 0, "smoothing_passes", ">= 0", smoothing_passes);
  Require(std::isfinite(speed_m_per_s) && speed_m_per_s > 0.0, "speed_m_per_s", "finite and > 0", speed_m_per_s);
  Require(std::isfinite(rate_hz) && rate_hz > 0.0, "rate_hz", "finite and > 0", rate_hz);
  for (int a = 0; a < 3; ++a) Require(std::isfinite(tool_axis_W[a]), "tool_axis_W", "finite", tool_axis_W[a]);
  for (const Vec3& p : path_W) {
    for (int a = 0; a < 3; ++a) Require(std::isfinite(p[a]), "path_W", "finite points", p[a]);
  }
  Require(path_W.size() != 1, "path_W", "empty (the default) or at least 2 points", static_cast<double>(path_W.size()));
  Require(std::isfinite(haptics.margin_m) && haptics.margin_m >= 0.0, "haptics.margin_m", "finite and >= 0",
          haptics.margin_m);
}

CurveResult RunCurve(const CurveConfig& config) {
  config.Validate();
  const std::vector<ForceModelKind> kinds =
      config.models.empty()
          ? std::vector<ForceModelKind>(haptics::AllForceModels().begin(), haptics::AllForceModels().end())
          : config.models;
  // What the curve will hold, before anything is built: the satellites of every model and, per
  // sample of the path at speed / rate, a pose and one result per model.
  const double model_count = static_cast<double>(kinds.size());
  const double satellites = haptics::LayoutSatelliteCount(config.haptics.layout);
  const std::string what = fmt::format("{:.0f} satellites for {:g} force models", satellites, model_count);
  if (const auto over = OverMemoryBudget(SatelliteBytes(satellites, model_count), what)) {
    const bool rings = config.haptics.layout.kind == haptics::LayoutKind::kRings;
    throw std::invalid_argument(std::string(rings ? "--rings/--per-ring" : "--satellites") + ": " + *over);
  }
  {
    const std::vector<Vec3> p = config.path_W.empty() ? DefaultPath(config.region, config.haptics.tool) : config.path_W;
    double length = 0.0;
    for (std::size_t i = 1; i < p.size(); ++i) length += (p[i] - p[i - 1]).norm();
    const double samples = std::floor(length / (config.speed_m_per_s / config.rate_hz)) + 2.0;
    if (const auto over =
            OverMemoryBudget(CurveSampleBytes(samples, model_count),
                             fmt::format("{:.4g} samples ({:.4g} m at {:g} m/s, {:g} Hz) for {:g} force models",
                                         samples, length, config.speed_m_per_s, config.rate_hz, model_count))) {
      throw std::invalid_argument("--speed/--rate: " + *over);
    }
  }
  std::vector<haptics::ForceModel> models;
  for (ForceModelKind k : kinds) models.push_back(haptics::MakeForceModel(k, config.haptics));

  haptics::RegionConfig region_options;
  region_options.shape = config.region;
  region_options.voxelised = config.voxel_size_m > 0.0;
  region_options.voxel_size_m = config.voxel_size_m > 0.0 ? config.voxel_size_m : 0.25e-3;
  region_options.padding_m = config.haptics.layout.aura_m + config.haptics.margin_m + 1e-3;
  region_options.smoothing_passes = config.smoothing_passes;
  const haptics::Region region = haptics::MakeRegion(region_options);
  if (region_options.voxelised && region.labelled_voxels == 0) {
    std::ostringstream msg;
    msg << "--voxel-size: at " << config.voxel_size_m * 1e3 << " mm no voxel centre of the "
        << haptics::ToString(config.region)
        << " region is inside it, so there is nothing to feel; voxel sizes are in metres (0.00025 is 0.25 mm)";
    throw std::invalid_argument(msg.str());
  }

  const std::vector<Vec3> path =
      config.path_W.empty() ? DefaultPath(config.region, config.haptics.tool) : config.path_W;
  Vec3 axis = config.tool_axis_W.norm() > 0.0 ? config.tool_axis_W.normalized() : DefaultToolAxis(config.region);
  Pose X = Pose::Identity();
  X.linear() = haptics::RotationWithZAxis(axis);

  CurveResult out;
  out.region_objects = region.object_count;
  out.region_voxels = region.labelled_voxels;
  const double dt = 1.0 / config.rate_hz;
  const std::vector<Vec3> tips = SamplePath(path, config.speed_m_per_s * dt);
  const haptics::ToolSurfaceDistance surface_distance(config.haptics.tool);
  for (ForceModelKind k : kinds) out.models.push_back(ModelTrace{k, {}, {}, {}, {}, 0.0, 0.0});

  for (std::size_t i = 0; i < tips.size(); ++i) {
    X.translation() = tips[i];
    out.t_s.push_back(i * dt);
    out.X_WT.push_back(X);
    out.tool_distance_m.push_back(surface_distance(X, *region.exact));
    for (std::size_t m = 0; m < models.size(); ++m) {
      out.models[m].results.push_back(models[m].Evaluate(X, *region.field));
    }
  }

  // Metrics: run metrics from the samples; probe metrics in standard configurations.
  const haptics::ProbeRegions probes = haptics::MakeProbeRegions(region_options);
  const Pose& X_end = out.X_WT.back();
  const Vec3 motion = (path.back() - path.front()).normalized();
  Vec3 across = motion.cross(X_end.linear().col(0));
  if (across.norm() < 1e-6) across = motion.cross(X_end.linear().col(1));
  for (std::size_t m = 0; m < models.size(); ++m) {
    ModelTrace& trace = out.models[m];
    std::vector<haptics::RunSample> samples(out.t_s.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
      samples[i] = {out.t_s[i], out.X_WT[i].translation(), trace.results[i].force_W, out.tool_distance_m[i],
                    out.X_WT[i].linear()};
    }
    trace.run_metrics = haptics::ComputeRunMetrics(samples);
    trace.count_spread = haptics::CountSpread(trace.kind, config.haptics, *region.field, X_end);
    trace.shape_spread = haptics::ShapeSpread(trace.kind, config.haptics, probes);
    trace.ripple = haptics::Ripple(trace.kind, config.haptics, probes);
    trace.loop_energy_J = haptics::LoopEnergy(trace.kind, config.haptics, *region.field, X_end, motion, across);
  }
  return out;
}

}  // namespace hapnav::sim
