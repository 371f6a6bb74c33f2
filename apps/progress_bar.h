#pragma once
// A one-line progress bar with an ETA on stderr, for the long commands (run, compare, study);
// silent unless stderr is a terminal. The wall clock is read for the display only, never for
// the simulation.
#include <chrono>
#include <string>

#include "sim/common/setup_progress.h"

namespace hapnav::apps {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  /// Draws the bar at `fraction` done (0…1), with `detail` after it (e.g. "12/64 trials").
  void operator()(double fraction, const std::string& detail = {});

 private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
};

/// The setup steps of a command (sim/common/setup_progress.h: loading, voxelising, field builds) on one
/// line of stderr, "LABEL: setup 3/6: mesh facial_nerve: … (4.2 s)", each step replacing the
/// last; silent unless stderr is a terminal, so piped and tested commands keep their one line of
/// error. Installs itself as the setup listener; Finish (or the destructor) clears the line and
/// removes the listener. `also` (when set) hears every step too, terminal or not (--timings).
class SetupProgressLine {
 public:
  explicit SetupProgressLine(std::string label, sim::SetupListener also = {});
  ~SetupProgressLine();
  SetupProgressLine(const SetupProgressLine&) = delete;
  SetupProgressLine& operator=(const SetupProgressLine&) = delete;
  void Finish();

 private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  sim::SetupListener also_;
};

}  // namespace hapnav::apps
