#include "sim/curve/curve_report.h"

#include "sim/common/number_format.h"

#include <cmath>
#include <string>

#include <fmt/format.h>
#include <fmt/ostream.h>

namespace hapnav::sim {

void WriteForcesCsv(const CurveResult& r, std::ostream& out) {
  std::string line = "t,tip_x,tip_y,tip_z,qw,qx,qy,qz,tool_distance";
  for (const ModelTrace& m : r.models) {
    const std::string name(haptics::ToString(m.kind));
    for (const char* col : {"_fx", "_fy", "_fz", "_mag", "_contacts", "_opposed", "_crossed"}) {
      line.append(",").append(name).append(col);
    }
  }
  out << line << '\n';
  for (std::size_t i = 0; i < r.t_s.size(); ++i) {
    const haptics::Pose& X = r.X_WT[i];
    const Eigen::Quaterniond q(X.linear());
    line = FormatNumber(r.t_s[i]);
    for (double v : {X.translation().x(), X.translation().y(), X.translation().z(), q.w(), q.x(), q.y(), q.z(),
                     r.tool_distance_m[i]}) {
      line.append(",").append(FormatNumber(v));
    }
    for (const ModelTrace& m : r.models) {
      const haptics::ForceResult& f = m.results[i];
      line += fmt::format(",{},{},{},{},{},{},{}", FormatNumber(f.force_W.x()), FormatNumber(f.force_W.y()),
                          FormatNumber(f.force_W.z()), FormatNumber(f.force_W.norm()), f.contacts, f.opposed ? 1 : 0,
                          f.crossed);
    }
    out << line << '\n';
  }
}

void WriteMetricsCsv(const CurveResult& r, std::ostream& out) {
  out << "model,count_spread,shape_spread,ripple,jump_N_per_mm,jitter_deg_per_mm,onset_mm,loop_energy_J,peak_N\n";
  for (const ModelTrace& m : r.models) {
    const auto& rm = m.run_metrics;
    out << fmt::format("{},{},{},{},{},{},{},{},{}\n", haptics::ToString(m.kind), FormatNumber(m.count_spread.value),
                       FormatNumber(m.shape_spread.value), FormatNumber(m.ripple), FormatNumber(rm.jump_N_per_mm),
                       FormatNumber(rm.jitter_deg_per_mm),
                       rm.onset_mm ? FormatNumber(*rm.onset_mm) : std::string("none"), FormatNumber(m.loop_energy_J),
                       FormatNumber(rm.peak_N));
  }
}

}  // namespace hapnav::sim
