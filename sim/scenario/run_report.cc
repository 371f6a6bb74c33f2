#include "sim/scenario/run_report.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "sim/common/csv_text.h"
#include "sim/common/number_format.h"

namespace hapnav::sim {
namespace {

std::string UnfeltJson(const haptics::UnfeltContactCount& u) {
  const bool any = u.unfelt_ticks > 0;
  return fmt::format(
      ", \"contact_ticks\": {}, \"unfelt_contact_ticks\": {}, \"deepest_unfelt_m\": {}, "
      "\"first_unfelt_s\": {}",
      u.contact_ticks, u.unfelt_ticks, any ? JsonNumber(u.deepest_unfelt_m) : std::string("null"),
      u.first_unfelt_s ? JsonNumber(*u.first_unfelt_s) : std::string("null"));
}

}  // namespace

int MaxContacts(const ModelRun& m) { return m.max_contacts; }

std::string UnfeltContactWarning(const ModelRun& m) {
  const haptics::UnfeltContactCount& u = m.unfelt;
  if (u.unfelt_ticks == 0) return {};
  return fmt::format(
      "warning: {}: {} of {} ticks in contact with untouchable tissue unfelt (force below half of g(m + δ + d)), "
      "deepest unfelt {:.3f} mm, first at {:.3f} s",
      haptics::ToString(m.kind), u.unfelt_ticks, u.contact_ticks, u.deepest_unfelt_m * 1e3,
      u.first_unfelt_s.value_or(0.0));
}

void WriteSummaryJson(const RunOutput& run, std::ostream& out, const std::function<void(std::ostream&)>& extra) {
  out << "{\n";
  out << "  \"scenario\": " << JsonString(run.scenario_name) << ",\n";
  out << "  \"ticks\": " << run.tick_count << ",\n";
  out << "  \"duration_s\": " << JsonNumber(run.duration_s) << ",\n";
  const TrackingStats& tr = run.tracking;
  out << "  \"tracking\": {\"max_m\": " << JsonNumber(tr.max_m) << ", \"rms_m\": " << JsonNumber(tr.rms_m)
      << ", \"tolerance_m\": " << JsonNumber(tr.tolerance_m) << ", \"ticks_beyond_tolerance\": " << tr.ticks_beyond
      << ", \"first_beyond_s\": " << (tr.ticks_beyond > 0 ? JsonNumber(tr.first_beyond_s) : std::string("null"))
      << ", \"max_at_s\": " << JsonNumber(tr.max_at_s)
      << ", \"cause\": " << (tr.followed ? std::string("null") : JsonString(tr.cause)) << "},\n";
  out << "  \"tracking_error_max_mm\": " << JsonNumber(tr.max_m * 1e3) << ",\n";
  out << "  \"tracking_tolerance_mm\": " << JsonNumber(tr.tolerance_m * 1e3) << ",\n";
  out << "  \"trajectory_followed\": " << (tr.followed ? "true" : "false") << ",\n";
  const HoldStats& h = run.hold;
  out << "  \"hold\": {\"until_settled\": " << (h.until_settled ? "true" : "false")
      << ", \"trajectory_end_s\": " << JsonNumber(h.trajectory_end_s) << ", \"hold_s\": " << JsonNumber(h.hold_s)
      << ", \"max_hold_s\": " << JsonNumber(h.max_hold_s)
      << ", \"settle_tolerance_m\": " << JsonNumber(h.settle_tolerance_m)
      << ", \"settled\": " << (h.settled ? "true" : "false")
      << ", \"settled_after_s\": " << (h.settled ? JsonNumber(h.settled_after_s) : std::string("null"))
      << ", \"final_distance_m\": " << JsonNumber(h.final_distance_m) << "},\n";
  out << "  \"untouchable_lipschitz\": " << JsonNumber(run.untouchable_lipschitz) << ",\n";
  out << "  \"untouchable_smoothing_passes\": " << run.untouchable_smoothing_passes << ",\n";
  // The user's joint and tissue names beside their ticks.csv columns (sim/common/csv_text.h).
  const std::vector<std::string> columns = TicksColumns(run);
  std::size_t column = kFixedTicksColumns;
  out << "  \"joint_columns\": [";
  for (std::size_t i = 0; i < run.movable_joints.size(); ++i, ++column) {
    out << (i ? ", " : "") << "{\"column\": " << JsonString(columns[column])
        << ", \"joint\": " << JsonString(run.joint_names[static_cast<std::size_t>(run.movable_joints[i])]) << "}";
  }
  out << "],\n  \"tissue_columns\": [";
  for (std::size_t i = 0; i < run.tissue_names.size(); ++i, ++column) {
    out << (i ? ", " : "") << "{\"column\": " << JsonString(columns[column])
        << ", \"tissue\": " << JsonString(run.tissue_names[i]) << "}";
  }
  out << "],\n";
  out << "  \"models\": [";
  for (std::size_t i = 0; i < run.models.size(); ++i) {
    const ModelRun& m = run.models[i];
    const haptics::RunMetrics& r = m.metrics;
    out << (i ? ",\n" : "\n") << "    {\"model\": " << JsonString(std::string(haptics::ToString(m.kind)))
        << ", \"jump_N_per_mm\": " << JsonNumber(r.jump_N_per_mm)
        << ", \"jitter_deg_per_mm\": " << JsonNumber(r.jitter_deg_per_mm)
        << ", \"onset_mm\": " << (r.onset_mm ? JsonNumber(*r.onset_mm) : std::string("null"))
        << ", \"peak_N\": " << JsonNumber(r.peak_N) << ", \"max_contacts\": " << MaxContacts(m) << UnfeltJson(m.unfelt)
        << "}";
  }
  out << (run.models.empty() ? "],\n" : "\n  ],\n");
  out << "  \"contact_count\": " << run.contacts.size() << ",\n";
  out << "  \"contacts\": [";
  for (std::size_t i = 0; i < run.contacts.size(); ++i) {
    const ContactEvent& e = run.contacts[i];
    out << (i ? ",\n" : "\n") << "    {\"tissue\": " << JsonString(e.tissue)
        << ", \"start_s\": " << JsonNumber(e.start_s) << ", \"end_s\": " << JsonNumber(e.end_s)
        << ", \"deepest_m\": " << JsonNumber(e.deepest_m) << "}";
  }
  out << (run.contacts.empty() ? "],\n" : "\n  ],\n");
  out << "  \"clicks\": [";
  for (std::size_t i = 0; i < run.clicks.size(); ++i) {
    const ClickRecord& c = run.clicks[i];
    out << (i ? ",\n" : "\n") << "    {\"u\": " << c.click.u << ", \"v\": " << c.click.v
        << ", \"t_s\": " << (c.click.timed ? JsonNumber(c.click.t_s) : std::string("null")) << ", \"tick\": " << c.tick
        << ", \"outcome\": " << JsonString(ToString(c.result.outcome))
        << ", \"changed\": " << (c.result.changed() ? "true" : "false") << ", \"region\": " << c.result.region_id
        << ", \"object\": " << c.result.object_id << ", \"object_name\": " << JsonString(c.object_name)
        << ", \"share\": " << JsonNumber(c.result.share) << ", \"message\": " << JsonString(DescribeClick(c)) << "}";
  }
  out << (run.clicks.empty() ? "]" : "\n  ]");
  if (extra) {
    out << ",\n";
    extra(out);
  }
  out << "\n}\n";
}

std::string TrackingWarning(const RunOutput& run) {
  const TrackingStats& tr = run.tracking;
  if (tr.followed) return {};
  const haptics::Vec3& p = tr.max_target_W;
  return fmt::format(
      "warning: the tool did not follow its trajectory: its tip was farther than run.tracking_tolerance ({:g} mm) "
      "from its target on {} of {} ticks from {:.3f} s, up to {:.3g} mm at {:.3f} s (target [{:.4g}, {:.4g}, {:.4g}] "
      "m): "
      "{}",
      tr.tolerance_m * 1e3, tr.ticks_beyond, run.tick_count, tr.first_beyond_s, tr.max_m * 1e3, tr.max_at_s, p.x(),
      p.y(), p.z(), tr.cause);
}

std::string SettleWarning(const RunOutput& run) {
  const HoldStats& h = run.hold;
  if (h.settled) return {};
  if (!h.until_settled && run.duration_s < h.trajectory_end_s) return {};  // cut short on purpose
  return fmt::format(
      "warning: the arm did not settle: its tip ends {:.3g} mm from the last waypoint, farther than "
      "run.settle_tolerance ({:g} mm) over the last {:g} s, after holding {:.3f} s{}",
      h.final_distance_m * 1e3, h.settle_tolerance_m * 1e3, kSettleWindowS, h.hold_s,
      h.until_settled ? " (run.max_hold)" : " (run.duration)");
}

void WriteModelMetricsCsv(const RunOutput& run, std::ostream& out) {
  out << "model,jump_N_per_mm,jitter_deg_per_mm,onset_mm,peak_N,contacts,contact_ticks,unfelt_contact_ticks\n";
  for (const ModelRun& m : run.models) {
    const haptics::RunMetrics& r = m.metrics;
    out << fmt::format("{},{},{},{},{},{},{},{}\n", haptics::ToString(m.kind), FormatNumber(r.jump_N_per_mm),
                       FormatNumber(r.jitter_deg_per_mm), r.onset_mm ? FormatNumber(*r.onset_mm) : std::string("none"),
                       FormatNumber(r.peak_N), MaxContacts(m), m.unfelt.contact_ticks, m.unfelt.unfelt_ticks);
  }
}

}  // namespace hapnav::sim
