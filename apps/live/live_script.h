#pragma once
// The scripted input of `hapnav live --script EVENTS.yaml` (docs/live.md "Scripts"): timed mouse
// moves, button presses, clicks, wheel turns, keys and model switches, played into the window as
// if a person did them, so that the window can be driven and checked without anyone at it.
//
//   events:
//     - {t: 0.5, move: [400, 216]}    # the pointer to pixel (column, row) of the camera view
//     - {t: 0.6, click: [400, 216]}   # a left click there: down in one frame, up in the next
//     - {t: 1.0, press: left}         # a button down where the pointer is (left or right)
//     - {t: 1.4, release: left}
//     - {t: 1.5, scroll: -2}          # wheel notches (positive: away from the user)
//     - {t: 2.0, key_down: space}     # a key held (space: the mouse master's clutch) ...
//     - {t: 2.5, key_up: space}       # ... and let go; `key: NAME` taps it (down, then up)
//     - {t: 3.0, support: sum}        # the force model whose force goes to the device
//     - {t: 3.0, plot: sum}           # plot that model's |F| too (again: no longer)
//     - {t: 3.5, motion_scale: 0.5}   # the teleoperation scales (as the panel's sliders)
//     - {t: 3.5, force_scale: 2}
//     - {t: 4.0, aura: 0.003}         # the force models rebuilt with this aura, m (the panel's slider)
//     - {t: 4.0, stiffness: 500}      # ... and the mapping's stiffness, N/m
//     - {t: 4.5, layout: tip}         # ... and the satellite layout (cube26, rings, fibonacci, surface, tip)
//     - {t: 4.5, margin: 0.0002}      # ... and the field margin, m
//     - {t: 5.0, profile: desktop}    # the device profile (touch, omni, desktop, premium15_6dof)
//     - {t: 5.0, latency: 0.02}       # the channels' one-way latency, s
//     - {t: 5.0, passivity: on}       # the passivity controller, on or off
//
// Times are seconds since the window's first frame, ≥ 0, in any order (played sorted, file
// order among equal times). Pixels are the camera view's, so a script does not depend on the
// window's layout. Keys: space, escape, tab, enter, up, down, left, right, page_up, page_down
// and a–z, 0–9.
//
// Frames: ScriptPlayer::Advance plays, each frame, the events due by then in order, but stops
// after the first that changes a button or a key, so that every press and release has a frame of
// its own (a click's release comes a frame after its press) and the window sees each of them.

#include <cstdint>
#include <deque>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sim/common/input_error.h"

namespace hapnav::apps {

enum class ScriptAction {
  kMove,
  kClick,
  kPress,
  kRelease,
  kScroll,
  kKeyDown,
  kKeyUp,
  kKeyTap,
  kSupport,
  kPlot,
  kMotionScale,
  kForceScale,
  kAura,
  kStiffness,
  kLayout,
  kMargin,
  kProfile,
  kLatency,
  kPassivity
};

struct ScriptEvent {
  double t_s = 0.0;
  ScriptAction action = ScriptAction::kMove;
  int u = 0, v = 0;       ///< move, click: the camera view's pixel (column, row)
  int button = 0;         ///< click, press, release: 0 left, 1 right
  double scroll = 0.0;    ///< scroll: notches
  double value = 0.0;     ///< motion_scale, force_scale: the scale; aura, margin (m), stiffness (N/m), latency (s)
  bool on = false;        ///< passivity: on
  std::string name;       ///< key_*: the key's name; support, plot: the model's; layout, profile: theirs
  sim::InputPlace place;  ///< where the event stands in its file
};

/// The events of a script file, sorted by time (stable).
struct LiveScript {
  std::filesystem::path file;
  std::vector<ScriptEvent> events;
};

/// Reads a script (see the file comment). Throws sim::ConfigError naming the file, the line and
/// the key for anything else: a missing or unknown key, none or two actions in one event, a
/// negative time, a pixel that is not two integers, an unknown button, key, layout or device
/// profile name, a number out of its range (not finite included; latency beyond
/// sim::LiveConfig's max_latency_s), passivity not on or off. Model names are checked by the
/// window against the scenario's models (ScriptEvent::place says where).
LiveScript LoadLiveScript(const std::filesystem::path& file);

/// Whether `name` is a key a script may name.
bool IsScriptKey(const std::string& name);

/// The input a script holds at a frame: pointer, buttons, keys, wheel.
struct ScriptInput {
  bool has_pointer = false;  ///< false until the first move or click
  double u = 0.0, v = 0.0;   ///< the pointer, view pixels (the pixel's centre: column + 0.5)
  bool buttons[2] = {false, false};
  std::vector<std::string> keys_down;               ///< held keys, in the order pressed
  double scroll = 0.0;                              ///< notches turned in this frame
  std::vector<std::string> supports;                ///< models asked for in this frame, in order
  std::vector<std::string> plots;                   ///< models whose plotting is toggled in this frame, in order
  std::optional<double> motion_scale, force_scale;  ///< asked for in this frame (the last one of each)
  std::optional<double> aura_m, stiffness_N_per_m;  ///< asked for in this frame (the last one of each)
  std::optional<std::string> layout;                ///< asked for in this frame (the last one)
  std::optional<double> margin_m;                   ///< asked for in this frame (the last one)
  std::optional<std::string> profile;               ///< asked for in this frame (the last one)
  std::optional<double> latency_s;                  ///< asked for in this frame (the last one)
  std::optional<bool> passivity;                    ///< asked for in this frame (the last one)
  bool KeyDown(const std::string& name) const;
};

/// Plays a script frame by frame (see the file comment).
class ScriptPlayer {
 public:
  explicit ScriptPlayer(const LiveScript& script) : events_(script.events) {}
  /// The input of the frame at time t_s (frames in increasing time): the events due by t_s
  /// applied in order, up to and including the first that changes a button or a key; a click's
  /// or a key tap's release in the next frame.
  const ScriptInput& Advance(double t_s);
  /// Every event played (and no release still to come).
  bool finished() const { return next_ == events_.size() && pending_release_.empty(); }

 private:
  struct Release {
    bool key;
    int button;
    std::string name;
  };
  std::vector<ScriptEvent> events_;
  std::size_t next_ = 0;
  std::deque<Release> pending_release_;
  ScriptInput input_;
};

}  // namespace hapnav::apps
