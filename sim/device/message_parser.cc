#include "sim/device/message_parser.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "sim/device/json_cursor.h"

namespace hapnav::sim {
namespace {

int Width(std::string_view s) noexcept { return static_cast<int>(s.size()); }

// The fields of one object: names in a fixed table, each seen at most once (a bit per field).
template <std::size_t N>
struct FieldSet {
  const char* object;  // the object's path for messages ("" for the top level)
  std::array<std::string_view, N> names;
  unsigned seen = 0;

  // Index of `key`, or a refusal (unknown, duplicate).
  Refusal Find(std::string_view key, int& index, RefusalDetail& why) noexcept {
    for (std::size_t i = 0; i < N; ++i) {
      if (names[i] != key) continue;
      if (seen & (1u << i)) {
        why.Set("%s%s%.*s: given twice", object, *object ? "." : "", Width(key), key.data());
        return Refusal::kDuplicateField;
      }
      seen |= 1u << i;
      index = static_cast<int>(i);
      return Refusal::kNone;
    }
    why.Set("%s%s%.*s: not a field of the contract", object, *object ? "." : "", Width(key), key.data());
    return Refusal::kUnknownField;
  }
  Refusal CheckAll(RefusalDetail& why) const noexcept {
    for (std::size_t i = 0; i < N; ++i) {
      if (!(seen & (1u << i))) {
        why.Set("%s%s%.*s: missing", object, *object ? "." : "", Width(names[i]), names[i].data());
        return Refusal::kMissingField;
      }
    }
    return Refusal::kNone;
  }
};

// One object: '{' members '}', each member's value read by `value(index)`.
template <std::size_t N, class ReadValue>
Refusal ReadObject(JsonCursor& c, FieldSet<N>& fields, RefusalDetail& why, ReadValue&& value) noexcept {
  if (!c.Consume('{')) {
    if (*fields.object && !c.AtEnd() && !c.Peek('{')) {
      why.Set("%s: expected an object (byte %zu)", fields.object, c.offset());
      return Refusal::kWrongType;
    }
    return c.Expected("'{'", why);
  }
  if (c.Consume('}')) return fields.CheckAll(why);
  while (true) {
    std::string_view key;
    if (const Refusal r = c.String(key, why, {}); r != Refusal::kNone) return r;
    if (!c.Consume(':')) return c.Expected("':'", why);
    int index = -1;
    if (const Refusal r = fields.Find(key, index, why); r != Refusal::kNone) return r;
    if (const Refusal r = value(index); r != Refusal::kNone) return r;
    if (c.Consume(',')) continue;
    if (c.Consume('}')) break;
    return c.Expected("',' or '}'", why);
  }
  return fields.CheckAll(why);
}

Refusal ReadVec3(JsonCursor& c, haptics::Vec3& out, RefusalDetail& why, std::string_view field) noexcept {
  double v[3];
  if (const Refusal r = c.Numbers(v, 3, why, field); r != Refusal::kNone) return r;
  out = haptics::Vec3(v[0], v[1], v[2]);
  return Refusal::kNone;
}

Refusal Finish(JsonCursor& c, RefusalDetail& why) noexcept {
  if (!c.AtEnd()) return c.Expected("the end of the datagram after the object", why);
  return Refusal::kNone;
}

Refusal CheckSize(std::string_view datagram, RefusalDetail& why) noexcept {
  if (datagram.size() > kMaxDatagramBytes) {
    why.Set("%zu bytes, more than the %zu accepted", datagram.size(), kMaxDatagramBytes);
    return Refusal::kOversize;
  }
  return Refusal::kNone;
}

}  // namespace

std::string_view ToString(Refusal refusal) noexcept {
  switch (refusal) {
    case Refusal::kNone:
      return "none";
    case Refusal::kOversize:
      return "oversize";
    case Refusal::kSyntax:
      return "syntax";
    case Refusal::kUnknownField:
      return "unknown_field";
    case Refusal::kDuplicateField:
      return "duplicate_field";
    case Refusal::kMissingField:
      return "missing_field";
    case Refusal::kWrongType:
      return "wrong_type";
    case Refusal::kNonFinite:
      return "non_finite";
    case Refusal::kBadQuaternion:
      return "bad_quaternion";
    case Refusal::kOutOfRange:
      return "out_of_range";
    case Refusal::kStaleSequence:
      return "stale_sequence";
    case Refusal::kForeignSender:
      return "foreign_sender";
    case Refusal::kSocketError:
      return "socket_error";
  }
  return "unknown";
}

void RefusalDetail::Set(const char* format, ...) noexcept {
  va_list args;
  va_start(args, format);
  const int n = std::vsnprintf(text_.data(), text_.size(), format, args);
  va_end(args);
  length_ = n < 0 ? 0 : std::min(static_cast<std::size_t>(n), text_.size() - 1);
}

Refusal ParseDeviceState(std::string_view datagram, DeviceStateMessage& out, RefusalDetail& why) noexcept {
  why.Clear();
  if (const Refusal r = CheckSize(datagram, why); r != Refusal::kNone) return r;
  JsonCursor c(datagram);
  FieldSet<5> top{"", {"seq", "t", "measured_cp", "measured_cv", "buttons"}};
  const Refusal r = ReadObject(c, top, why, [&](int field) noexcept -> Refusal {
    switch (field) {
      case 0:
        return c.Sequence(out.seq, why, "seq");
      case 1:
        return c.Number(out.t_s, why, "t");
      case 2: {
        FieldSet<2> cp{"measured_cp", {"position", "orientation"}};
        return ReadObject(c, cp, why, [&](int f) noexcept -> Refusal {
          if (f == 0) return ReadVec3(c, out.p_DH_m, why, "measured_cp.position");
          double q[4];
          if (const Refusal rq = c.Numbers(q, 4, why, "measured_cp.orientation"); rq != Refusal::kNone) return rq;
          const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
          if (!(std::abs(norm - 1.0) <= kQuaternionNormTolerance)) {
            why.Set("measured_cp.orientation: norm %.9g, not 1 within %g", norm, kQuaternionNormTolerance);
            return Refusal::kBadQuaternion;
          }
          // [x, y, z, w] (ROS order) → Eigen's (w, x, y, z).
          out.q_DH = Eigen::Quaterniond(q[3] / norm, q[0] / norm, q[1] / norm, q[2] / norm);
          return Refusal::kNone;
        });
      }
      case 3:
        return ReadVec3(c, out.v_DH_m_per_s, why, "measured_cv");
      default: {
        FieldSet<2> buttons{"buttons", {"clutch", "coag"}};
        return ReadObject(c, buttons, why, [&](int f) noexcept -> Refusal {
          return f == 0 ? c.Bool(out.clutch, why, "buttons.clutch") : c.Bool(out.coag, why, "buttons.coag");
        });
      }
    }
  });
  if (r != Refusal::kNone) return r;
  return Finish(c, why);
}

Refusal ParseDeviceCommand(std::string_view datagram, DeviceCommandMessage& out, RefusalDetail& why) noexcept {
  why.Clear();
  if (const Refusal r = CheckSize(datagram, why); r != Refusal::kNone) return r;
  JsonCursor c(datagram);
  FieldSet<7> top{"", {"seq", "t", "answers", "answers_t", "servo_cf", "operating_state", "gain"}};
  const Refusal r = ReadObject(c, top, why, [&](int field) noexcept -> Refusal {
    switch (field) {
      case 0:
        return c.Sequence(out.seq, why, "seq");
      case 1:
        return c.Number(out.t_s, why, "t");
      case 2:
        return c.Sequence(out.answers, why, "answers");
      case 3:
        return c.Number(out.answers_t_s, why, "answers_t");
      case 4: {
        FieldSet<2> cf{"servo_cf", {"force", "torque"}};
        return ReadObject(c, cf, why, [&](int f) noexcept -> Refusal {
          if (f == 0) return ReadVec3(c, out.force_N, why, "servo_cf.force");
          haptics::Vec3 torque;
          if (const Refusal rt = ReadVec3(c, torque, why, "servo_cf.torque"); rt != Refusal::kNone) return rt;
          if (!torque.isZero(0.0)) {
            why.Set("servo_cf.torque: a 3-DoF bridge sends zero torque, got [%g, %g, %g]", torque.x(), torque.y(),
                    torque.z());
            return Refusal::kOutOfRange;
          }
          return Refusal::kNone;
        });
      }
      case 5: {
        std::string_view name;
        if (const Refusal rs = c.String(name, why, "operating_state"); rs != Refusal::kNone) return rs;
        for (BridgeState s :
             {BridgeState::kDisabled, BridgeState::kEnabled, BridgeState::kRamping, BridgeState::kFault}) {
          if (ToString(s) == name) {
            out.operating_state = s;
            return Refusal::kNone;
          }
        }
        why.Set("operating_state: \"%.*s\" is not DISABLED, ENABLED, RAMPING or FAULT", Width(name), name.data());
        return Refusal::kOutOfRange;
      }
      default: {
        if (const Refusal rg = c.Number(out.gain, why, "gain"); rg != Refusal::kNone) return rg;
        if (!(out.gain >= 0.0 && out.gain <= 1.0)) {
          why.Set("gain: %.9g is not in [0, 1]", out.gain);
          return Refusal::kOutOfRange;
        }
        return Refusal::kNone;
      }
    }
  });
  if (r != Refusal::kNone) return r;
  return Finish(c, why);
}

}  // namespace hapnav::sim
