#include "apps/live_command.h"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <system_error>

#include <fmt/format.h>

#include "apps/live/live_script.h"
#include "apps/live/live_window.h"
#include "apps/live/live_workstation.h"
#include "apps/live/mouse_master.h"
#include "apps/live/scene_view.h"
#include "apps/live/view_clicks.h"
#include "apps/live_options.h"
#include "apps/live_recording.h"
#include "apps/usage_error.h"
#include "haptics/force_model.h"
#include "sim/common/input_file.h"
#include "sim/live/live_session.h"
#include "sim/live/replay_master.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_view.h"

namespace hapnav::apps {
namespace {

constexpr const char* kCommand = "hapnav live";

struct LiveCommandFlags {
  std::string scenario;
  std::string camera;
  std::string device = "mouse";
  std::string script;
  std::string screenshot;
  std::string record;
  bool no_plot = false;
  double hand_stiffness_N_per_m = MouseMasterConfig{}.hand_stiffness_N_per_m;
  double fps = 60.0;
  bool no_3d = false;
  bool port_given = false;
  LiveFlags live;
};

// The window and, with --record, the recording: each tick to both, the window last (a recording
// that cannot be written stops the run before the window shows the tick).
class BothSinks final : public sim::LiveTickSink {
 public:
  BothSinks(sim::LiveTickSink& window, sim::LiveTickSink* recording) : window_(window), recording_(recording) {}
  void Begin(const sim::RunOutput& run) override {
    if (recording_) recording_->Begin(run);
    window_.Begin(run);
  }
  void Tick(const sim::LiveTick& tick) override {
    if (recording_) recording_->Tick(tick);
    window_.Tick(tick);
  }
  void Timing(const sim::LoopTimingSummary& so_far) override { window_.Timing(so_far); }

 private:
  sim::LiveTickSink& window_;
  sim::LiveTickSink* recording_;
};

// Every `support` event names one of the session's models.
void CheckScriptModels(const LiveScript& script, const std::vector<haptics::ForceModelKind>& models) {
  for (const ScriptEvent& e : script.events) {
    if (e.action != ScriptAction::kSupport && e.action != ScriptAction::kPlot) continue;
    const auto kind = haptics::ParseForceModelKind(e.name);
    if (!kind || std::find(models.begin(), models.end(), *kind) == models.end()) {
      std::string names;
      for (haptics::ForceModelKind k : models) names += (names.empty() ? "" : ", ") + std::string(haptics::ToString(k));
      throw UsageError(
          fmt::format("{}: '{}' is not one of the scenario's models ({})", e.place.ToString(), e.name, names));
    }
  }
}

// The screenshot's folder must exist: a run of seconds should not end in a file it cannot write.
void CheckScreenshot(const std::string& file) {
  if (file.empty()) return;
  const std::filesystem::path path(file);
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw UsageError("--screenshot: " + file + ": the folder " + dir.string() + " does not exist");
  }
  if (std::filesystem::is_directory(path, ec)) throw UsageError("--screenshot: " + file + ": is a directory");
}

int Live(const LiveCommandFlags& flags) {
  const DeviceChoice device = ParseDeviceFlag(flags.device, true);
  if (!(flags.hand_stiffness_N_per_m > 0 && std::isfinite(flags.hand_stiffness_N_per_m))) {
    throw UsageError(fmt::format("--hand-stiffness: must be finite and > 0, got {}", flags.hand_stiffness_N_per_m));
  }
  if (!(flags.fps >= 1 && flags.fps <= 240))
    throw UsageError(fmt::format("--fps: must be in [1, 240], got {}", flags.fps));
  CheckScreenshot(flags.screenshot);
  std::optional<LiveScript> script;
  if (!flags.script.empty()) script = LoadLiveScript(flags.script);  // sim::ConfigError: exit 2 (main)
  sim::Scenario scenario;
  try {
    scenario = sim::LoadScenario(flags.scenario);
  } catch (const sim::ConfigError& e) {
    throw UsageError(e.what());
  }
  if (scenario.volume.file.empty()) {
    throw UsageError(scenario.file.string() +
                     ": world.anatomy.volume: the live view needs a label volume to link its regions to objects");
  }
  sim::CameraSpec camera;
  try {
    camera = sim::FindCamera(scenario, flags.camera);
  } catch (const sim::ConfigError& e) {
    throw UsageError(std::string("--camera: ") + e.what());
  }
  LiveFlags live = flags.live;
  // The mouse master and a replay talk to the bridge over loopback on a free port unless one is asked for.
  std::optional<sim::RecordedHand> hand = PrepareMaster(device, flags.port_given, live);
  const sim::LiveConfig config = LiveConfigFrom(live, scenario);
  // A display that cannot open is said before anything is built.
  try {
    LiveWindow::CheckDisplay();
  } catch (const DisplayError& e) {
    throw UsageError(e.what());
  }

  StopSignals signals;  // blocked before any thread starts (threads inherit the mask)
  std::unique_ptr<sim::LiveSession> session;
  try {
    session = std::make_unique<sim::LiveSession>(scenario, config);
  } catch (const std::system_error& e) {
    const bool host = e.code() == std::errc::address_not_available;
    throw UsageError(std::string(host ? "--host" : "--port") + ": " + e.what());
  }
  if (script) CheckScriptModels(*script, session->models());
  // The view, rendered offscreen before the window's context exists.
  const sim::ScenarioView view = sim::PerceiveScenario(scenario, session->world().assets->anatomy, camera.name);
  ViewClicks clicks(view, *session);
  std::optional<LiveRecording> recording;
  if (!flags.record.empty()) {
    recording.emplace(flags.record);
    recording->Open();
  }

  WorkstationLayout layout;
  layout.view_width = view.view.colour.cols;
  layout.view_height = view.view.colour.rows;
  if (flags.no_3d) layout.scene_size = 0;
  std::optional<LiveWindow> window;
  try {
    window.emplace(layout.window_width(), layout.window_height(), "hapnav live: " + scenario.file.stem().string());
  } catch (const DisplayError& e) {
    throw UsageError(e.what());
  }
  std::unique_ptr<MouseMaster> mouse;
  if (device.kind == DeviceChoice::Kind::kMouse) {
    MouseMasterConfig m;
    m.hand_stiffness_N_per_m = flags.hand_stiffness_N_per_m;
    mouse = std::make_unique<MouseMaster>(session->port(), m);
  }
  // The 3D view's renderer on a thread of its own (its EGL context apart from the window's).
  std::unique_ptr<SceneView> scene;
  if (layout.scene_size > 0) {
    scene =
        std::make_unique<SceneView>(view.tissue.objects, session->world().model, session->world().slave->config().X_WB,
                                    scenario.tool, layout.scene_size, layout.scene_size);
    for (const std::string& w : scene->warnings()) std::cerr << kCommand << ": warning: " << w << '\n';
  }
  WorkstationConfig look;
  look.frame_period_s = 1.0 / flags.fps;
  if (hand) look.master = "replay of " + device.replay.string();
  look.real_device = device.kind == DeviceChoice::Kind::kNetwork;
  LiveWorkstation station(*window, layout, scenario, *session, view, clicks, mouse.get(), scene.get(),
                          script ? &*script : nullptr, std::cout, look);
  std::cout << fmt::format(
                   "{}: a {}x{} window; the camera view '{}' ({}x{} px) at its origin; {} on udp {}:{}; support "
                   "model {}{}{}\n",
                   kCommand, layout.window_width(), layout.window_height(), camera.name, layout.view_width,
                   layout.view_height,
                   mouse  ? "the mouse master"
                   : hand ? "replaying the hand of " + hand->file.string()
                          : std::string("listening for a network device"),
                   live.host, session->port(), haptics::ToString(session->support()), LinkAtStart(config),
                   script ? ", playing " + flags.script : std::string())
            << std::flush;

  // A replay's client starts last, so its clock starts at the loop's first tick (replay_master.h).
  std::optional<sim::ReplayMaster> replay;
  if (hand) replay.emplace(std::move(*hand), session->port(), config.device.period_s);
  bool closed = false;
  BothSinks sinks(station, recording ? &*recording : nullptr);
  const sim::LiveResult result = session->Run(
      &sinks,
      [&] {
        closed = station.Frame() || closed;
        return closed || signals.Poll() != 0;
      },
      [](std::string_view line) { std::cerr << kCommand << ": " << line << '\n'; });
  signals.Restore();
  // The last frame shows every tick: it is the screenshot.
  cv::Mat pixels;
  station.Frame(true, flags.screenshot.empty() ? nullptr : &pixels);
  mouse.reset();
  replay.reset();
  if (scene)
    std::cout << fmt::format("{}: the 3D view drew {} frames{}\n", kCommand, scene->frames(),
                             scene->error().empty() ? "" : " (" + scene->error() + ")");
  PrintLiveSummary(result, kCommand, std::cout);
  std::cout << fmt::format("  window: {} frames ({:.0f} per second), {} clicks on the view\n", station.frames(),
                           station.fps(), station.clicks());
  if (!flags.screenshot.empty()) {
    WritePng(pixels, flags.screenshot);
    std::cout << "wrote " << flags.screenshot << '\n';
  }
  if (!recording) return 0;
  return recording->Finish(result, config, session->port(), !flags.no_plot && scenario.plots, "live");
}

}  // namespace

void AddLiveCommand(CLI::App& app, int* exit_code) {
  auto f = std::make_shared<LiveCommandFlags>();
  CLI::App* cmd = app.add_subcommand(
      "live",
      "Run a scenario live in a window: the microscope view (click a region to mark or release its object "
      "untouchable, as `hapnav click` finds it; the force reads the new field from the next haptic tick), the tool "
      "and its force drawn over it, a plot of the models' force magnitude with the contact events, the support "
      "model to switch, the run's parameters and the haptic loop's period p50/p99/max and overruns. The slave and "
      "the force models run on a 1 kHz thread as in `serve`; the master is the mouse (--device mouse: right drag, "
      "wheel, space for the clutch) or a network device (--device network, docs/device.md). Headless and "
      "scriptable: --script EVENTS.yaml (docs/live.md), --screenshot FILE.png, --exit-after S. Exits 2 on a bad "
      "scenario, script or option, or a display that cannot open.");
  cmd->add_option("SCENARIO", f->scenario, "scenario YAML file (with a label volume and a camera)")->required();
  cmd->add_option("--camera", f->camera, "the camera whose view is shown (default: the scenario's first)");
  cmd->add_option("--device", f->device,
                  "the master: mouse (the window's virtual master), network, or replay:DIR (the hand of a recording, "
                  "DIR/device.csv; the run lasts as long as the recording unless --exit-after says)")
      ->capture_default_str();
  cmd->add_option("--script", f->script, "play these timed mouse and key events instead of the window's input");
  cmd->add_option("--screenshot", f->screenshot, "write the last frame of the window to this PNG file");
  cmd->add_option(
      "--record", f->record,
      "write ticks.csv, summary.json, metrics.csv, device.csv and forces.png to this directory, as `serve` does");
  cmd->add_flag("--no-plot", f->no_plot, "with --record: no forces.png (an earlier one is removed)");
  cmd->add_option("--hand-stiffness", f->hand_stiffness_N_per_m,
                  "the mouse master's hand, N/m: the force moves the handle by F/k")
      ->capture_default_str();
  cmd->add_flag("--no-3d", f->no_3d, "no 3D view (it renders on a thread of its own: spare a slow machine)");
  cmd->add_option("--fps", f->fps, "frames per second at most (the loop keeps its 1 kHz)")->capture_default_str();
  AddLiveFlags(*cmd, f->live, "close after this many seconds of the loop (0: when the window closes, or on SIGINT)");
  cmd->callback([f, exit_code, cmd] {
    f->port_given = cmd->count("--port") > 0;
    *exit_code = Live(*f);
  });
}

}  // namespace hapnav::apps
