#pragma once
// What `hapnav serve` and `hapnav live` share: the device bridge's and the teleoperation link's
// flags and their checks (sim/live/live_session.h LiveConfig), the signals that end a live run,
// and the summary both print.

#include <signal.h>

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "sim/live/live_session.h"
#include "sim/live/recorded_hand.h"
#include "sim/scenario/scenario.h"

namespace hapnav::apps {

/// The live run's flags (docs/device.md "hapnav serve").
struct LiveFlags {
  std::string host = "127.0.0.1";
  int port = 47011;
  double exit_after_s = 0.0;
  std::string profile = "touch";
  std::string support;
  double motion_scale = 0.2;
  double force_scale = 1.0;
  double watchdog_timeout_s = 0.05;
  double watchdog_ramp_s = 0.05;
  double enable_ramp_s = 0.1;
  int rt_priority = 0;
  double latency_s = 0.0;  ///< both teleoperation channels' one-way latency at the start, s
  bool passivity = false;  ///< the passivity controller on from the start
};

/// Adds the flags of LiveFlags to `cmd`; `exit_after_help` says what --exit-after ends.
void AddLiveFlags(CLI::App& cmd, LiveFlags& f, const std::string& exit_after_help);

/// The session's config from the flags, checked against `scenario` (--support one of its models).
/// Throws UsageError naming the flag and the value.
sim::LiveConfig LiveConfigFrom(const LiveFlags& f, const sim::Scenario& scenario);

/// What the start line says of the link when --latency or --passivity changed it: ", latency N ms
/// one way" and/or ", passivity controller on"; "" for the ideal link without the controller.
std::string LinkAtStart(const sim::LiveConfig& config);

/// The master `--device` names: the live window's mouse, a network device, or a recording's hand
/// played back ("replay:DIR", sim/live/replay_master.h).
struct DeviceChoice {
  enum class Kind { kMouse, kNetwork, kReplay };
  Kind kind = Kind::kNetwork;
  std::filesystem::path replay;  ///< the recording's directory (kReplay)
  /// The master is a device client of the bridge over loopback (a free port unless --port says).
  bool loopback() const noexcept { return kind != Kind::kNetwork; }
};

/// Parses --device: "network", "replay:DIR", and "mouse" when `mouse_allowed`. Throws UsageError
/// naming the flag and the value.
DeviceChoice ParseDeviceFlag(const std::string& value, bool mouse_allowed);

/// What a loopback master changes in the flags before LiveConfigFrom: a free port unless
/// `port_given`. For a replay, also loads the recording's hand (throws sim::InputError naming the
/// file, line and column: exit 2) and, without --exit-after, sets the run's length to the
/// recording's.
std::optional<sim::RecordedHand> PrepareMaster(const DeviceChoice& device, bool port_given, LiveFlags& flags);

/// Prints the run's loop timing, device counters and slave figures, prefixed with `command`.
void PrintLiveSummary(const sim::LiveResult& r, const char* command, std::ostream& out);

// SIGINT, SIGTERM and SIGHUP end the run as --exit-after does: they are blocked in every thread
// while the loop runs and taken by the recording thread (sigtimedwait), so the recording is still
// written. Afterwards the mask is restored: a signal while the files are written aborts them
// whole (sim/common/staging_signals.h).
class StopSignals {
 public:
  StopSignals() {
    sigemptyset(&set_);
    for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&set_, s);
    pthread_sigmask(SIG_BLOCK, &set_, &previous_);
  }
  ~StopSignals() { Restore(); }
  void Restore() {
    if (restored_) return;
    restored_ = true;
    pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
  }
  /// The signal that asked to stop, 0 when none has.
  int Poll() {
    const timespec zero{0, 0};
    const int s = sigtimedwait(&set_, nullptr, &zero);
    if (s > 0) received_ = s;
    return received_;
  }

 private:
  sigset_t set_, previous_;
  bool restored_ = false;
  int received_ = 0;
};

}  // namespace hapnav::apps
