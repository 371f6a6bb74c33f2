#include "sim/live/recorded_hand.h"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "sim/common/input_error.h"
#include "sim/common/input_file.h"

namespace hapnav::sim {
namespace {

// The columns a replay needs, in RecordedHandRow's order.
constexpr std::array<std::string_view, 13> kColumns = {"t",  "px", "py", "pz", "qx",     "qy",  "qz",
                                                       "qw", "vx", "vy", "vz", "clutch", "coag"};
enum Column { kT, kPx, kPy, kPz, kQx, kQy, kQz, kQw, kVx, kVy, kVz, kClutch, kCoag };

// device.csv prints 9 significant digits: a component reads back within 5e-9 of itself, relative,
// so a norm at the bridge's bound reads back within 1e-8 of it.
constexpr double kRounding = 1 + 1e-8;

// `line` split at commas: each field and its 1-based character column.
struct Field {
  std::string_view text;
  int column = 1;
};
void Split(std::string_view line, std::vector<Field>& fields) {
  fields.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
    fields.push_back(Field{line.substr(start, end - start), static_cast<int>(start) + 1});
    if (comma == std::string_view::npos) return;
    start = comma + 1;
  }
}

}  // namespace

double RecordedHand::duration_s(double period_s) const noexcept {
  return rows.empty() ? 0.0 : rows.back().t_s - rows.front().t_s + period_s;
}

std::size_t RecordedHand::IndexAt(double t_s, std::size_t from) const noexcept {
  std::size_t i = from < rows.size() ? from : 0;
  if (i > 0 && rows[i].t_s > t_s) i = 0;
  while (i + 1 < rows.size() && rows[i + 1].t_s <= t_s) ++i;
  return i;
}

RecordedHand LoadRecordedHand(const std::filesystem::path& dir, double max_position_m, double max_speed_m_per_s) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw InputError({dir, 0, 0, {}},
                     "not a directory (a replay plays a recording of `serve --record DIR` or `live --record DIR`)");
  }
  RecordedHand hand;
  hand.file = dir / "device.csv";
  if (const auto problem = InputFileProblem(hand.file)) {
    throw InputError({hand.file, 0, 0, {}}, *problem + " (a recording of `serve --record` or `live --record` has it)");
  }
  std::ifstream in(hand.file);
  if (!in) throw InputError({hand.file, 0, 0, {}}, "cannot be opened");
  std::string line;
  if (!std::getline(in, line)) throw InputError({hand.file, 1, 1, {}}, "empty: expected the header line");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<Field> fields;
  Split(line, fields);
  const std::size_t width = fields.size();
  std::array<std::size_t, kColumns.size()> at{};
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    std::size_t j = 0;
    while (j < width && fields[j].text != kColumns[c]) ++j;
    if (j == width) {
      throw InputError({hand.file, 1, 1, std::string(kColumns[c])},
                       "missing column: the header must name t, px, py, pz, qx, qy, qz, qw, vx, vy, vz, clutch, coag");
    }
    at[c] = j;
  }

  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    Split(line, fields);
    if (fields.size() != width) {
      throw InputError({hand.file, number, 1, {}}, fmt::format("{} fields, the header has {}", fields.size(), width));
    }
    std::array<double, kColumns.size()> v{};
    for (std::size_t c = 0; c < kColumns.size(); ++c) {
      const Field& f = fields[at[c]];
      const char* end = f.text.data() + f.text.size();
      const auto [stop, error] = std::from_chars(f.text.data(), end, v[c]);
      if (f.text.empty() || error != std::errc() || stop != end || !std::isfinite(v[c])) {
        throw InputError({hand.file, number, f.column, std::string(kColumns[c])},
                         fmt::format("'{}' is not a finite number", f.text));
      }
      if ((c == kClutch || c == kCoag) && v[c] != 0.0 && v[c] != 1.0) {
        throw InputError({hand.file, number, f.column, std::string(kColumns[c])},
                         fmt::format("'{}': a button is 0 or 1", f.text));
      }
    }
    const auto place = [&](Column c) {
      return InputPlace{hand.file, number, fields[at[c]].column, std::string(kColumns[c])};
    };
    RecordedHandRow row;
    row.t_s = v[kT];
    if (!hand.rows.empty() && !(row.t_s > hand.rows.back().t_s)) {
      throw InputError(place(kT),
                       fmt::format("t {} is not after the previous row's {}", row.t_s, hand.rows.back().t_s));
    }
    row.p_DH_m = haptics::Vec3(v[kPx], v[kPy], v[kPz]);
    if (row.p_DH_m.norm() > max_position_m * kRounding) {
      throw InputError(place(kPx), fmt::format("the handle {:.4g} m from D's origin, beyond the bridge's {:g} m",
                                               row.p_DH_m.norm(), max_position_m));
    }
    Eigen::Quaterniond q(v[kQw], v[kQx], v[kQy], v[kQz]);
    if (std::abs(q.norm() - 1.0) > 1e-4) {
      throw InputError(place(kQx), fmt::format("the quaternion's norm is {:.6g}, not 1 within 1e-4", q.norm()));
    }
    row.q_DH = q.normalized();
    row.v_DH_m_per_s = haptics::Vec3(v[kVx], v[kVy], v[kVz]);
    if (row.v_DH_m_per_s.norm() > max_speed_m_per_s * kRounding) {
      throw InputError(place(kVx), fmt::format("the handle's speed {:.4g} m/s is beyond the bridge's {:g} m/s",
                                               row.v_DH_m_per_s.norm(), max_speed_m_per_s));
    }
    // A value the bridge took at its bound may read back just beyond it: back to the bound.
    if (row.p_DH_m.norm() > max_position_m) row.p_DH_m *= max_position_m / row.p_DH_m.norm();
    if (row.v_DH_m_per_s.norm() > max_speed_m_per_s) row.v_DH_m_per_s *= max_speed_m_per_s / row.v_DH_m_per_s.norm();
    row.clutch = v[kClutch] == 1.0;
    row.coag = v[kCoag] == 1.0;
    hand.rows.push_back(row);
  }
  if (in.bad()) throw InputError({hand.file, number, 1, {}}, "reading failed");
  if (hand.rows.empty()) throw InputError({hand.file, 2, 1, {}}, "no rows after the header: nothing to replay");
  return hand;
}

}  // namespace hapnav::sim
