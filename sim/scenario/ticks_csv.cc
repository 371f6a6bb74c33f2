#include "sim/scenario/ticks_csv.h"

#include <stdexcept>

#include <fmt/format.h>

#include "sim/common/csv_text.h"
#include "sim/common/number_format.h"

namespace hapnav::sim {

std::vector<std::string> TicksColumns(const RunOutput& run) {
  std::vector<std::string> columns = {"t",     "target_x", "target_y",       "target_z",     "tip_x",
                                      "tip_y", "tip_z",    "tracking_error", "tool_distance"};
  for (int j : run.movable_joints) columns.push_back(ColumnName("q_", run.joint_names[static_cast<std::size_t>(j)]));
  for (const std::string& tissue : run.tissue_names) columns.push_back(ColumnName("depth_", tissue));
  for (const ModelRun& m : run.models) {
    const std::string name(haptics::ToString(m.kind));
    for (const char* col : {"_fx", "_fy", "_fz", "_mag", "_tx", "_ty", "_tz", "_contacts", "_opposed", "_crossed"}) {
      columns.push_back(name + col);
    }
  }
  MakeColumnsUnique(columns);
  return columns;
}

void TicksCsvWriter::Begin(const RunOutput& run) {
  joints_.assign(run.movable_joints.begin(), run.movable_joints.end());
  line_.clear();
  for (const std::string& c : TicksColumns(run)) line_.append(line_.empty() ? "" : ",").append(c);
  out_ << line_ << '\n';
}

void TicksCsvWriter::Tick(const TickRecord& t, std::span<const haptics::ForceResult> results) {
  line_ = FormatNumber(t.t_s);
  for (double v : {t.target_W.x(), t.target_W.y(), t.target_W.z(), t.tip_W.x(), t.tip_W.y(), t.tip_W.z(),
                   t.tracking_error_m, t.tool_distance_m}) {
    line_.append(",").append(FormatNumber(v));
  }
  for (std::size_t j : joints_) line_.append(",").append(FormatNumber(t.q[j]));
  for (double d : t.penetration_m) line_.append(",").append(FormatNumber(d));
  for (const haptics::ForceResult& f : results) {
    line_ += fmt::format(",{},{},{},{},{},{},{},{},{},{}", FormatNumber(f.force_W.x()), FormatNumber(f.force_W.y()),
                         FormatNumber(f.force_W.z()), FormatNumber(f.force_W.norm()), FormatNumber(f.torque_W.x()),
                         FormatNumber(f.torque_W.y()), FormatNumber(f.torque_W.z()), f.contacts, f.opposed ? 1 : 0,
                         f.crossed);
  }
  out_ << line_ << '\n';
  if (!out_) throw std::runtime_error(fmt::format("writing ticks.csv failed at t = {} s", FormatNumber(t.t_s)));
}

void WriteTicksCsv(const RunOutput& run, std::ostream& out) {
  TicksCsvWriter writer(out);
  writer.Begin(run);
  std::vector<haptics::ForceResult> results(run.models.size());
  for (std::size_t i = 0; i < run.ticks.size(); ++i) {
    for (std::size_t m = 0; m < run.models.size(); ++m) results[m] = run.models[m].results[i];
    writer.Tick(run.ticks[i], results);
  }
}

}  // namespace hapnav::sim
