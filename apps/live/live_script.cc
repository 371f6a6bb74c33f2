#include "apps/live/live_script.h"

#include <algorithm>
#include <array>
#include <stdexcept>

#include <fmt/format.h>

#include "haptics/device_profile.h"
#include "haptics/satellite_layout.h"
#include "sim/io/yaml_reader.h"
#include "sim/live/live_session.h"

namespace hapnav::apps {
namespace {

constexpr std::array<const char*, 10> kNamedKeys = {"space", "escape", "tab",   "enter",   "up",
                                                    "down",  "left",   "right", "page_up", "page_down"};

struct ActionKey {
  const char* key;
  ScriptAction action;
};
constexpr std::array<ActionKey, 19> kActions = {{{"move", ScriptAction::kMove},
                                                 {"click", ScriptAction::kClick},
                                                 {"press", ScriptAction::kPress},
                                                 {"release", ScriptAction::kRelease},
                                                 {"scroll", ScriptAction::kScroll},
                                                 {"key_down", ScriptAction::kKeyDown},
                                                 {"key_up", ScriptAction::kKeyUp},
                                                 {"key", ScriptAction::kKeyTap},
                                                 {"support", ScriptAction::kSupport},
                                                 {"plot", ScriptAction::kPlot},
                                                 {"motion_scale", ScriptAction::kMotionScale},
                                                 {"force_scale", ScriptAction::kForceScale},
                                                 {"aura", ScriptAction::kAura},
                                                 {"stiffness", ScriptAction::kStiffness},
                                                 {"layout", ScriptAction::kLayout},
                                                 {"margin", ScriptAction::kMargin},
                                                 {"profile", ScriptAction::kProfile},
                                                 {"latency", ScriptAction::kLatency},
                                                 {"passivity", ScriptAction::kPassivity}}};

int Button(const sim::YamlMap& m, const std::string& key) {
  const std::string name = m.String(key);
  if (name == "left") return 0;
  if (name == "right") return 1;
  m.Fail(key, "expected left or right, got '" + name + "'");
}

ScriptEvent ReadEvent(const sim::YamlMap& m) {
  ScriptEvent e;
  e.t_s = m.Number("t");
  if (e.t_s < 0) m.Fail("t", "must be >= 0 (seconds since the first frame)");
  const ActionKey* found = nullptr;
  for (const ActionKey& a : kActions) {
    if (!m.Has(a.key)) continue;
    if (found) m.Fail(a.key, std::string("one action per event, this one also has ") + found->key);
    found = &a;
  }
  if (!found) {
    m.Fail("",
           "expected one action: move, click, press, release, scroll, key_down, key_up, key, support, plot, "
           "motion_scale, force_scale, aura, stiffness, layout, margin, profile, latency or passivity");
  }
  e.action = found->action;
  e.place = m.Place(found->key);
  switch (e.action) {
    case ScriptAction::kMove:
    case ScriptAction::kClick: {
      const auto [u, v] = m.IntegerPair(found->key);
      e.u = u;
      e.v = v;
      break;
    }
    case ScriptAction::kPress:
    case ScriptAction::kRelease:
      e.button = Button(m, found->key);
      break;
    case ScriptAction::kScroll:
      e.scroll = m.Number(found->key);
      break;
    case ScriptAction::kMotionScale:
      e.value = m.Number(found->key);
      if (!(e.value > 0 && e.value <= 1)) m.Fail(found->key, "must be in (0, 1] (slave motion per master motion)");
      break;
    case ScriptAction::kForceScale:
      e.value = m.Number(found->key);
      if (!(e.value >= 0 && e.value <= 100)) m.Fail(found->key, "must be in [0, 100] (master force per slave force)");
      break;
    case ScriptAction::kAura:
      e.value = m.Number(found->key);
      if (!(e.value > 0 && e.value <= sim::LiveSession::kMaxAura_m)) {
        m.Fail(found->key, fmt::format("must be in (0, {:g}] (the aura, m)", sim::LiveSession::kMaxAura_m));
      }
      break;
    case ScriptAction::kStiffness:
      e.value = m.Number(found->key);
      if (!(e.value > 0 && e.value <= sim::LiveSession::kMaxStiffness_N_per_m)) {
        m.Fail(found->key, fmt::format("must be in (0, {:g}] (the mapping's stiffness, N/m)",
                                       sim::LiveSession::kMaxStiffness_N_per_m));
      }
      break;
    case ScriptAction::kLayout:
      e.name = m.String(found->key);
      if (!haptics::ParseLayoutKind(e.name)) {
        m.Fail(found->key, "unknown layout '" + e.name + "' (cube26, rings, fibonacci, surface, tip)");
      }
      break;
    case ScriptAction::kMargin:
      e.value = m.Number(found->key);
      if (!(e.value >= 0 && e.value <= sim::LiveSession::kMaxMargin_m)) {
        m.Fail(found->key, fmt::format("must be in [0, {:g}] (the field margin, m)", sim::LiveSession::kMaxMargin_m));
      }
      break;
    case ScriptAction::kProfile:
      e.name = m.String(found->key);
      try {
        haptics::FindDeviceProfile(e.name);
      } catch (const std::invalid_argument& error) {
        m.Fail(found->key, error.what());
      }
      break;
    case ScriptAction::kLatency: {
      e.value = m.Number(found->key);
      const double most = sim::LiveConfig{}.max_latency_s;
      if (!(e.value >= 0 && e.value <= most)) {
        m.Fail(found->key, fmt::format("must be in [0, {:g}] (the one-way latency, s)", most));
      }
      break;
    }
    case ScriptAction::kPassivity: {
      const std::string v = m.String(found->key);
      if (v != "on" && v != "off") m.Fail(found->key, "expected on or off, got '" + v + "'");
      e.on = v == "on";
      break;
    }
    case ScriptAction::kKeyDown:
    case ScriptAction::kKeyUp:
    case ScriptAction::kKeyTap:
      e.name = m.String(found->key);
      if (!IsScriptKey(e.name)) {
        m.Fail(found->key, "unknown key '" + e.name +
                               "' (space, escape, tab, enter, up, down, left, right, page_up, page_down, a-z, 0-9)");
      }
      break;
    case ScriptAction::kSupport:
    case ScriptAction::kPlot:
      e.name = m.String(found->key);
      break;
  }
  m.Finish();
  return e;
}

}  // namespace

bool IsScriptKey(const std::string& name) {
  if (name.size() == 1) return (name[0] >= 'a' && name[0] <= 'z') || (name[0] >= '0' && name[0] <= '9');
  return std::find(kNamedKeys.begin(), kNamedKeys.end(), name) != kNamedKeys.end();
}

LiveScript LoadLiveScript(const std::filesystem::path& file) {
  const sim::YamlMap root = sim::YamlMap::LoadFile(file);
  if (!root.Has("events")) root.Fail("events", "missing (required): the list of timed events");
  LiveScript script;
  script.file = file;
  for (const sim::YamlMap& m : root.Maps("events")) script.events.push_back(ReadEvent(m));
  root.Finish();
  std::stable_sort(script.events.begin(), script.events.end(),
                   [](const ScriptEvent& a, const ScriptEvent& b) { return a.t_s < b.t_s; });
  return script;
}

bool ScriptInput::KeyDown(const std::string& name) const {
  return std::find(keys_down.begin(), keys_down.end(), name) != keys_down.end();
}

const ScriptInput& ScriptPlayer::Advance(double t_s) {
  ScriptInput& in = input_;
  in.scroll = 0.0;
  in.supports.clear();
  in.plots.clear();
  in.motion_scale.reset();
  in.force_scale.reset();
  in.aura_m.reset();
  in.stiffness_N_per_m.reset();
  in.layout.reset();
  in.margin_m.reset();
  in.profile.reset();
  in.latency_s.reset();
  in.passivity.reset();
  auto release_key = [&in](const std::string& name) {
    const auto it = std::find(in.keys_down.begin(), in.keys_down.end(), name);
    if (it != in.keys_down.end()) in.keys_down.erase(it);
  };
  // A release still to come has this frame to itself.
  if (!pending_release_.empty()) {
    const Release r = pending_release_.front();
    pending_release_.pop_front();
    if (r.key) {
      release_key(r.name);
    } else {
      in.buttons[r.button] = false;
    }
    return in;
  }
  while (next_ < events_.size() && events_[next_].t_s <= t_s) {
    const ScriptEvent& e = events_[next_++];
    bool changed = false;
    switch (e.action) {
      case ScriptAction::kMove:
        in.has_pointer = true;
        in.u = e.u + 0.5;
        in.v = e.v + 0.5;
        break;
      case ScriptAction::kClick:
        in.has_pointer = true;
        in.u = e.u + 0.5;
        in.v = e.v + 0.5;
        in.buttons[0] = true;
        pending_release_.push_back({false, 0, {}});
        changed = true;
        break;
      case ScriptAction::kPress:
      case ScriptAction::kRelease:
        in.buttons[e.button] = e.action == ScriptAction::kPress;
        changed = true;
        break;
      case ScriptAction::kScroll:
        in.scroll += e.scroll;
        break;
      case ScriptAction::kKeyDown:
        if (!in.KeyDown(e.name)) in.keys_down.push_back(e.name);
        changed = true;
        break;
      case ScriptAction::kKeyUp:
        release_key(e.name);
        changed = true;
        break;
      case ScriptAction::kKeyTap:
        if (!in.KeyDown(e.name)) in.keys_down.push_back(e.name);
        pending_release_.push_back({true, 0, e.name});
        changed = true;
        break;
      case ScriptAction::kSupport:
        in.supports.push_back(e.name);
        break;
      case ScriptAction::kPlot:
        in.plots.push_back(e.name);
        break;
      case ScriptAction::kMotionScale:
        in.motion_scale = e.value;
        break;
      case ScriptAction::kForceScale:
        in.force_scale = e.value;
        break;
      case ScriptAction::kAura:
        in.aura_m = e.value;
        break;
      case ScriptAction::kStiffness:
        in.stiffness_N_per_m = e.value;
        break;
      case ScriptAction::kLayout:
        in.layout = e.name;
        break;
      case ScriptAction::kMargin:
        in.margin_m = e.value;
        break;
      case ScriptAction::kProfile:
        in.profile = e.name;
        break;
      case ScriptAction::kLatency:
        in.latency_s = e.value;
        break;
      case ScriptAction::kPassivity:
        in.passivity = e.on;
        break;
    }
    if (changed) break;
  }
  return in;
}

}  // namespace hapnav::apps
