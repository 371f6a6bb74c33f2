#pragma once
// The live window's content (docs/live.md): the microscope view with its region map, clickable,
// the tool and its force drawn over it; a live plot of the models' |F| with the contact events;
// panels for the support model, the run's parameters, the device and the haptic loop's timing.
//
// Threads: LiveSession::Run records on the thread that calls it, and that is the window's thread
// too: the ticks arrive through the session's lock-free ring (Tick, in order), and Run's stop
// poll, about every 2 ms, draws a frame when one is due (Frame). So nothing here is shared with
// the 1 kHz loop but what the session hands over without locks (RequestToggle, RequestSupport,
// IsMarked). With the mouse master its thread takes the hand (MouseMaster::SetHand).
//
// Input: the window's own mouse and keys, or — with a script — only the script's (live_script.h),
// mapped to the same handling. Left click on the view: mark or release the region's object
// (ViewClicks). With the mouse master: right drag moves the handle in the view's plane (the
// pointer's motion at the tool tip's depth), the wheel along the view's axis (0.5 mm of tool
// motion per notch, positive into the scene), page up/down likewise at 5 mm/s, space held is the
// clutch, c held the coag pedal. Escape closes the window.

#include <chrono>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/live/live_display.h"
#include "apps/live/live_script.h"
#include "apps/live/live_window.h"
#include "apps/live/mouse_master.h"
#include "apps/live/scene_view.h"
#include "apps/live/view_clicks.h"
#include "sim/live/live_session.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_view.h"

namespace hapnav::apps {

struct WorkstationConfig {
  double frame_period_s = 1.0 / 60.0;  ///< a frame at most this often, s
  double plot_span_s = 5.0;            ///< the plot's window, s
  double arrow_m_per_N = 15e-3;        ///< the force arrow's length per newton, drawn in the world, m/N
  double scroll_step_m = 0.5e-3;       ///< tool motion per wheel notch along the view's axis, m
  double key_speed_m_per_s = 5e-3;     ///< tool speed with page up/down held, m/s
  double scene_period_s = 0.05;        ///< a 3D frame asked for at most this often, s
  std::string master;                  ///< the Device panel's name of the master; empty: mouse or network
  /// The master is a real device on the network (--device network): a profile allowing more
  /// force than the run started with is refused while it runs.
  bool real_device = false;
};

/// The window's layout: the view at the window's origin, 1:1; the plot below it; the panels right of
/// both; the 3D view right of the panels, its status below it.
struct WorkstationLayout {
  int view_width = 0, view_height = 0;
  int panel_width = 440, plot_height = 250;
  int scene_size = 480;  ///< the 3D view's side, right of the panels; 0: no 3D view
  int window_width() const { return view_width + panel_width + scene_size; }
  int window_height() const { return view_height + plot_height; }
};

class LiveWorkstation final : public sim::LiveTickSink {
 public:
  /// Everything referenced must outlive this; `mouse` null with a network device, `script` null
  /// for the window's own input. Uploads the view.
  LiveWorkstation(LiveWindow& window, const WorkstationLayout& layout, const sim::Scenario& scenario,
                  sim::LiveSession& session, const sim::ScenarioView& view, ViewClicks& clicks, MouseMaster* mouse,
                  SceneView* scene, const LiveScript* script, std::ostream& log, const WorkstationConfig& config = {});
  ~LiveWorkstation() override;

  void Begin(const sim::RunOutput& run) override;
  void Tick(const sim::LiveTick& tick) override;
  void Timing(const sim::LoopTimingSummary& so_far) override;

  /// Draws a frame if one is due (or `force`); true when the window asks to close (its close
  /// button, escape). `screenshot`: also read the frame back into `*screenshot`.
  bool Frame(bool force = false, cv::Mat* screenshot = nullptr);
  std::int64_t frames() const { return frames_; }
  int clicks() const { return clicks_; }
  /// Frames per second drawn so far.
  double fps() const;

 private:
  struct State;
  void ApplyInput(double t_s, double dt_s);
  void MoveMaster(double dt_s);
  void DrawView();
  void DrawPlot();
  void DrawPanels();
  /// The 3D view; with `wait_for_newest` (a screenshot), of the latest tick, waited for.
  void DrawScene(bool wait_for_newest);
  void SwitchSupport(std::size_t model);
  void SetScales(double motion_scale, double force_scale);
  void SetModelParameters(const sim::LiveModelParameters& p);
  void SetProfile(const std::string& name);
  void SetLatency(double latency_s);
  void SetPassivity(bool on);
  void Say(const std::string& line);

  LiveWindow& window_;
  WorkstationLayout layout_;
  const sim::Scenario& scenario_;
  sim::LiveSession& session_;
  const sim::ScenarioView& view_;
  ViewClicks& view_clicks_;
  MouseMaster* mouse_;
  SceneView* scene_;
  std::ostream& log_;
  WorkstationConfig config_;
  std::unique_ptr<State> state_;
  std::optional<ScriptPlayer> script_;
  Texture texture_, scene_texture_;
  std::int64_t frames_ = 0;
  int clicks_ = 0;
};

}  // namespace hapnav::apps
