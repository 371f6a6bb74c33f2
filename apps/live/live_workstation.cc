#include "apps/live/live_workstation.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <span>

#include <fmt/format.h>
#include <imgui.h>

#include "haptics/device_profile.h"
#include "haptics/satellite_layout.h"
#include "perception/pinhole_camera.h"

namespace hapnav::apps {
namespace {

using haptics::Vec3;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kMessages = 8;
// How long a screenshot waits for the 3D view to draw the latest tick (llvmpipe takes 10–50 ms a frame).
constexpr double kScreenshotSceneTimeout_s = 10.0;
constexpr ImGuiWindowFlags kFixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                    ImGuiWindowFlags_NoSavedSettings;

// A distinct colour per model in the plot's legend.
ImU32 ModelColour(std::size_t i) {
  static constexpr ImU32 kColours[] = {IM_COL32(255, 170, 60, 255),  IM_COL32(90, 180, 255, 255),
                                       IM_COL32(120, 220, 120, 255), IM_COL32(230, 100, 230, 255),
                                       IM_COL32(250, 250, 110, 255), IM_COL32(110, 230, 230, 255),
                                       IM_COL32(250, 120, 120, 255), IM_COL32(200, 200, 200, 255)};
  return kColours[i % (sizeof(kColours) / sizeof(kColours[0]))];
}

int GlfwKey(const std::string& name) {
  if (name == "space") return GLFW_KEY_SPACE;
  if (name == "escape") return GLFW_KEY_ESCAPE;
  if (name == "page_up") return GLFW_KEY_PAGE_UP;
  if (name == "page_down") return GLFW_KEY_PAGE_DOWN;
  if (name.size() == 1 && name[0] >= 'a' && name[0] <= 'z') return GLFW_KEY_A + (name[0] - 'a');
  return GLFW_KEY_UNKNOWN;
}

}  // namespace

struct LiveWorkstation::State {
  State(int models, int samples, int tissues) : history(models, samples, 10), contacts(tissues) {}
  ForceHistory history;
  ContactLog contacts;
  sim::LiveTick latest;
  bool have_tick = false;
  sim::LoopTimingSummary timing;
  bool have_timing = false;
  std::vector<std::string> messages;
  std::vector<char> plotted;  // per model (char: ImGui::Checkbox takes bool*, vector<bool> has none)
  std::size_t support = 0;
  double motion_scale = 1.0, force_scale = 1.0;  // the link's, as last asked
  float motion_slider = 1.0f, force_slider = 1.0f;
  float aura_slider_mm = 2.0f, stiffness_slider = 350.0f;  // the models', as last asked
  float margin_slider_mm = 0.0f;
  sim::LiveModelParameters models_asked;  // the models' parameters as last asked
  int profile_choice = 0;                 // index into haptics::DeviceProfiles(), as last asked
  std::string profile_refused;            // why the last profile change was refused ("" none)
  float latency_slider_ms = 0.0f;
  bool passivity = false;
  // The mouse master's hand in D and the linear map of tool motion in W to handle motion in D.
  Vec3 hand_D = Vec3::Zero();
  haptics::Mat3 D_per_W = haptics::Mat3::Identity();
  bool clutch = false, coag = false, close = false, page_up = false, page_down = false;
  Clock::time_point first_frame, last_frame, last_scene_request;
  OrbitCamera orbit;
  perception::PinholeCamera scene_camera;  // the camera of the 3D frame shown
  bool have_scene = false;
  sim::LiveSatellites satellites;  // the support model's, as last handed over
  std::vector<int> tissue_fields;  // per field: the tissue object (index) it belongs to, −1 none
  bool started = false;
};

LiveWorkstation::LiveWorkstation(LiveWindow& window, const WorkstationLayout& layout, const sim::Scenario& scenario,
                                 sim::LiveSession& session, const sim::ScenarioView& view, ViewClicks& clicks,
                                 MouseMaster* mouse, SceneView* scene, const LiveScript* script, std::ostream& log,
                                 const WorkstationConfig& config)
    : window_(window),
      layout_(layout),
      scenario_(scenario),
      session_(session),
      view_(view),
      view_clicks_(clicks),
      mouse_(mouse),
      scene_(scene),
      log_(log),
      config_(config) {
  const int samples = std::max(2, static_cast<int>(std::lround(config.plot_span_s / 0.01)));
  state_ = std::make_unique<State>(static_cast<int>(session.models().size()), samples,
                                   session.world().slave->tissue_count());
  State& s = *state_;
  s.plotted.assign(session.models().size(), 0);
  const auto support = std::find(session.models().begin(), session.models().end(), session.support());
  s.support = static_cast<std::size_t>(support - session.models().begin());
  s.plotted[s.support] = 1;
  // The motion map is affine (scale, rotation, anchor): its linear part from three differences.
  const Vec3 start = session.start_tip_W();
  const Vec3 d0 = session.DevicePointFor(start);
  for (int i = 0; i < 3; ++i) s.D_per_W.col(i) = (session.DevicePointFor(start + 1e-3 * Vec3::Unit(i)) - d0) / 1e-3;
  s.hand_D = d0;
  s.motion_scale = session.config().link.mapping.motion_scale;
  s.force_scale = session.config().link.mapping.force_scale;
  s.motion_slider = static_cast<float>(s.motion_scale);
  s.force_slider = static_cast<float>(s.force_scale);
  s.models_asked = session.model_parameters();
  s.aura_slider_mm = static_cast<float>(s.models_asked.aura_m * 1e3);
  s.stiffness_slider = static_cast<float>(s.models_asked.stiffness_N_per_m);
  s.margin_slider_mm = static_cast<float>(s.models_asked.margin_m * 1e3);
  const std::span<const haptics::DeviceProfile> profiles = haptics::DeviceProfiles();
  for (std::size_t i = 0; i < profiles.size(); ++i) {
    if (profiles[i].name == session.profile().name) s.profile_choice = static_cast<int>(i);
  }
  s.latency_slider_ms = static_cast<float>(session.latency_s() * 1e3);
  s.passivity = session.passivity();
  s.latest = session.MakeTick();
  s.satellites = session.MakeSatellites();
  s.orbit.target_W = start;
  // Which tissue each untouchable field is of: by label (a volume object's name is "label#id").
  const haptics::UntouchableField& field = session.world().field;
  for (int f = 0; f < field.object_count(); ++f) {
    int tissue = -1;
    for (std::size_t i = 0; i < view.tissue.names.size(); ++i) {
      const std::string& name = view.tissue.names[i];
      if (name == field.name(f) || name.substr(0, name.find('#')) == field.name(f)) tissue = static_cast<int>(i);
    }
    s.tissue_fields.push_back(tissue);
  }
  if (script) script_.emplace(*script);
  texture_.Upload(view_clicks_.Picture());
}

LiveWorkstation::~LiveWorkstation() = default;

void LiveWorkstation::Begin(const sim::RunOutput& /*run*/) {}

void LiveWorkstation::Tick(const sim::LiveTick& tick) {
  State& s = *state_;
  s.history.Add(tick.record.t_s, tick.results);
  const std::size_t before = s.contacts.events().size();
  s.contacts.Add(tick.record.t_s, tick.record.penetration_m);
  for (std::size_t i = before; i < s.contacts.events().size(); ++i) {
    const ContactEvent& e = s.contacts.events()[i];
    Say(fmt::format("contact with {} {} at {:.3f} s{}", session_.world().slave->tissue_name(e.tissue),
                    e.begins ? "begins" : "ends", e.t_s,
                    e.begins ? std::string() : fmt::format(" ({:.3f} mm deep)", e.depth_m * 1e3)));
  }
  s.latest = tick;
  s.have_tick = true;
}

void LiveWorkstation::Timing(const sim::LoopTimingSummary& so_far) {
  state_->timing = so_far;
  state_->have_timing = true;
}

void LiveWorkstation::SwitchSupport(std::size_t model) {
  State& s = *state_;
  if (s.support == model || !session_.RequestSupport(model)) return;
  s.support = model;
  Say(fmt::format("support model {} from the next tick", haptics::ToString(session_.models()[model])));
}

void LiveWorkstation::SetScales(double motion_scale, double force_scale) {
  State& s = *state_;
  if (!session_.RequestScales(motion_scale, force_scale)) {
    Say(fmt::format("scales refused: motion {:g} (in (0, 1]), force {:g} (in [0, 100])", motion_scale, force_scale));
    return;
  }
  // The mouse master's map of tool motion to handle motion is R_WDᵀ / s.
  s.D_per_W *= s.motion_scale / motion_scale;
  s.motion_scale = motion_scale;
  s.force_scale = force_scale;
  s.motion_slider = static_cast<float>(motion_scale);
  s.force_slider = static_cast<float>(force_scale);
  Say(fmt::format("motion scale {:g}, force scale {:g} from the next tick (re-anchored where the tool is)",
                  motion_scale, force_scale));
}

void LiveWorkstation::SetModelParameters(const sim::LiveModelParameters& p) {
  State& s = *state_;
  const auto started = Clock::now();
  const auto show = [&s](const sim::LiveModelParameters& m) {
    s.aura_slider_mm = static_cast<float>(m.aura_m * 1e3);
    s.stiffness_slider = static_cast<float>(m.stiffness_N_per_m);
    s.margin_slider_mm = static_cast<float>(m.margin_m * 1e3);
  };
  try {
    session_.RequestModelParameters(p);
  } catch (const std::invalid_argument& e) {
    Say(std::string("models not rebuilt: ") + e.what());
    show(s.models_asked);
    return;
  }
  s.models_asked = p;
  show(p);
  Say(fmt::format(
      "force models rebuilt in {:.0f} ms with layout {}, aura {:g} mm, margin {:g} mm, stiffness {:g} N/m: the "
      "loop takes them at its next tick",
      std::chrono::duration<double>(Clock::now() - started).count() * 1e3, haptics::ToString(p.layout), p.aura_m * 1e3,
      p.margin_m * 1e3, p.stiffness_N_per_m));
}

void LiveWorkstation::SetProfile(const std::string& name) {
  State& s = *state_;
  const haptics::DeviceProfile& now = session_.profile();
  const haptics::DeviceProfile& start = session_.config().device.profile;
  const auto keep = [&] {
    for (std::size_t i = 0; i < haptics::DeviceProfiles().size(); ++i) {
      if (haptics::DeviceProfiles()[i].name == now.name) s.profile_choice = static_cast<int>(i);
    }
  };
  std::string why;
  try {
    const haptics::DeviceProfile& p = haptics::FindDeviceProfile(name);
    if (config_.real_device && p.max_force_N > start.max_force_N) {
      why = fmt::format(
          "a network device is connected, started as {} (max {:g} N): a profile allowing more force ({}, {:g} N) is "
          "refused while it runs (restart with --profile {})",
          start.name, start.max_force_N, p.name, p.max_force_N, p.name);
    } else {
      why = session_.RequestProfile(name);
    }
  } catch (const std::invalid_argument& e) {
    why = e.what();
  }
  if (!why.empty()) {
    s.profile_refused = "profile " + name + " refused: " + why;
    Say(s.profile_refused);
    keep();
    return;
  }
  s.profile_refused.clear();
  for (std::size_t i = 0; i < haptics::DeviceProfiles().size(); ++i) {
    if (haptics::DeviceProfiles()[i].name == name) s.profile_choice = static_cast<int>(i);
  }
  Say(fmt::format("device profile {} (max {:g} N) from the next tick", name,
                  haptics::FindDeviceProfile(name).max_force_N));
}

void LiveWorkstation::SetLatency(double latency_s) {
  State& s = *state_;
  if (!session_.RequestLatency(latency_s)) {
    Say(fmt::format("latency {:g} ms refused: in [0, {:g}] ms", latency_s * 1e3, session_.max_latency_s() * 1e3));
    s.latency_slider_ms = static_cast<float>(session_.latency_s() * 1e3);
    return;
  }
  s.latency_slider_ms = static_cast<float>(latency_s * 1e3);
  Say(fmt::format("latency {:g} ms (one way) from the next tick, a tick at a time", latency_s * 1e3));
}

void LiveWorkstation::SetPassivity(bool on) {
  state_->passivity = on;
  session_.RequestPassivity(on);
  Say(fmt::format("passivity controller {} from the next tick, ramped over {} ms", on ? "on" : "off",
                  sim::LiveSession::kPassivityRampTicks));
}

void LiveWorkstation::Say(const std::string& line) {
  log_ << "hapnav live: " << line << '\n' << std::flush;
  std::vector<std::string>& m = state_->messages;
  m.push_back(line);
  if (m.size() > kMessages) m.erase(m.begin());
}

double LiveWorkstation::fps() const {
  const State& s = *state_;
  const double span = std::chrono::duration<double>(s.last_frame - s.first_frame).count();
  return frames_ > 1 && span > 0 ? static_cast<double>(frames_ - 1) / span : 0.0;
}

bool LiveWorkstation::Frame(bool force, cv::Mat* screenshot) {
  State& s = *state_;
  const Clock::time_point now = Clock::now();
  if (!force && s.started && std::chrono::duration<double>(now - s.last_frame).count() < config_.frame_period_s) {
    return s.close;
  }
  if (!s.started) {
    s.started = true;
    s.first_frame = s.last_frame = now;
  }
  const double t = std::chrono::duration<double>(now - s.first_frame).count();
  const double dt = std::chrono::duration<double>(now - s.last_frame).count();
  s.last_frame = now;
  window_.BeginFrame();
  ApplyInput(t, dt);
  ImGui::NewFrame();
  // A profile change the loop refused when it came to take it (the force grew since it was asked).
  sim::LiveSession::ProfileRefusal refused;
  if (session_.TakeProfileRefusal(refused)) {
    s.profile_refused = fmt::format(
        "profile {} refused by the loop: the force command ({:.2f} N) was beyond {:.2f} N, the smaller of the two "
        "profiles' max force, when it came to take it; ease off the contact first",
        refused.profile, refused.command_N, refused.max_force_N);
    Say(s.profile_refused);
    for (std::size_t i = 0; i < haptics::DeviceProfiles().size(); ++i) {
      if (haptics::DeviceProfiles()[i].name == session_.profile().name) s.profile_choice = static_cast<int>(i);
    }
  }
  MoveMaster(dt);
  DrawView();
  DrawPlot();
  DrawPanels();
  DrawScene(screenshot != nullptr);
  window_.Render();
  if (screenshot) *screenshot = window_.ReadPixels();
  window_.Present();
  ++frames_;
  return s.close || window_.ShouldClose();
}

void LiveWorkstation::ApplyInput(double t_s, double dt_s) {
  State& s = *state_;
  ImGuiIO& io = ImGui::GetIO();
  bool page_up = false, page_down = false, escape = false;
  if (script_) {
    // Only the script's input: the pointer in view pixels is the window's (the view sits at its origin, 1:1).
    const ScriptInput& in = script_->Advance(t_s);
    io.MousePos =
        in.has_pointer ? ImVec2(static_cast<float>(in.u), static_cast<float>(in.v)) : ImVec2(-FLT_MAX, -FLT_MAX);
    io.MouseDown[0] = in.buttons[0];
    io.MouseDown[1] = in.buttons[1];
    io.MouseWheel = static_cast<float>(in.scroll);
    s.clutch = in.KeyDown("space");
    s.coag = in.KeyDown("c");
    page_up = in.KeyDown("page_up");
    page_down = in.KeyDown("page_down");
    escape = in.KeyDown("escape");
    // Model names were checked against the session's when the script was loaded.
    const auto model_index = [this](const std::string& name) {
      const auto kind = haptics::ParseForceModelKind(name);
      return static_cast<std::size_t>(std::find(session_.models().begin(), session_.models().end(), *kind) -
                                      session_.models().begin());
    };
    for (const std::string& name : in.supports) SwitchSupport(model_index(name));
    for (const std::string& name : in.plots) s.plotted[model_index(name)] ^= 1;
    if (in.motion_scale || in.force_scale) {
      SetScales(in.motion_scale.value_or(s.motion_scale), in.force_scale.value_or(s.force_scale));
    }
    if (in.aura_m || in.stiffness_N_per_m || in.layout || in.margin_m) {
      sim::LiveModelParameters p = s.models_asked;
      p.aura_m = in.aura_m.value_or(p.aura_m);
      p.stiffness_N_per_m = in.stiffness_N_per_m.value_or(p.stiffness_N_per_m);
      p.margin_m = in.margin_m.value_or(p.margin_m);
      if (in.layout) p.layout = *haptics::ParseLayoutKind(*in.layout);  // checked when the script was loaded
      SetModelParameters(p);
    }
    if (in.profile) SetProfile(*in.profile);
    if (in.latency_s) SetLatency(*in.latency_s);
    if (in.passivity) SetPassivity(*in.passivity);
  } else {
    const bool keys = !io.WantCaptureKeyboard;
    s.clutch = keys && window_.KeyHeld(GlfwKey("space"));
    s.coag = keys && window_.KeyHeld(GlfwKey("c"));
    page_up = keys && window_.KeyHeld(GlfwKey("page_up"));
    page_down = keys && window_.KeyHeld(GlfwKey("page_down"));
    escape = keys && window_.KeyHeld(GlfwKey("escape"));
  }
  if (escape) s.close = true;
  s.page_up = page_up;
  s.page_down = page_down;
  static_cast<void>(dt_s);
}

void LiveWorkstation::MoveMaster(double dt_s) {
  State& s = *state_;
  const ImGuiIO& io = ImGui::GetIO();
  const ImVec2 mouse = io.MousePos;
  const bool in_view = !io.WantCaptureMouse && mouse.x >= 0 && mouse.y >= 0 && mouse.x < layout_.view_width &&
                       mouse.y < layout_.view_height;
  // The 3D view: orbit, pan, zoom.
  const float scene_x = static_cast<float>(layout_.view_width + layout_.panel_width);
  const bool in_scene = scene_ && !io.WantCaptureMouse && mouse.x >= scene_x && mouse.y >= 0 &&
                        mouse.x < scene_x + layout_.scene_size && mouse.y < layout_.scene_size;
  if (in_scene) {
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left, 0.0f)) s.orbit.Orbit(io.MouseDelta.x, io.MouseDelta.y);
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Right, 0.0f)) {
      s.orbit.Pan(io.MouseDelta.x, io.MouseDelta.y, layout_.scene_size);
    }
    if (io.MouseWheel != 0.0f) s.orbit.Zoom(io.MouseWheel);
  }
  // A left click on the view: the region's object, as `hapnav click` finds it.
  if (in_view && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    ++clicks_;
    Say(view_clicks_.Click(static_cast<int>(mouse.x), static_cast<int>(mouse.y)));
  }
  if (!mouse_) return;
  // The mouse master: motion in the view's plane at the tool tip's depth, and along its axis.
  const perception::PinholeCamera& cam = view_.camera.camera;
  const haptics::Mat3 R_WC = cam.X_WC.linear();
  const Vec3 tip_C = cam.X_WC.inverse() * s.latest.record.tip_W;
  const double m_per_px = std::max(tip_C.z(), cam.near_m) / cam.intrinsics.fx;
  Vec3 move_W = Vec3::Zero();
  if (in_view && ImGui::IsMouseDragging(ImGuiMouseButton_Right, 0.0f)) {
    move_W += m_per_px * (io.MouseDelta.x * R_WC.col(0) + io.MouseDelta.y * R_WC.col(1));
  }
  if (in_view) move_W += config_.scroll_step_m * io.MouseWheel * R_WC.col(2);
  const double key_step = config_.key_speed_m_per_s * dt_s;
  if (s.page_down) move_W += key_step * R_WC.col(2);
  if (s.page_up) move_W -= key_step * R_WC.col(2);
  s.hand_D += s.D_per_W * move_W;
  mouse_->SetHand(s.hand_D, s.clutch, s.coag);
}

namespace {

ImVec2 At(const Eigen::Vector2d& p) { return ImVec2(static_cast<float>(p.x()), static_cast<float>(p.y())); }

// An arrow from `a` to `b` with a head of `head` px.
void Arrow(ImDrawList* draw, ImVec2 a, ImVec2 b, ImU32 colour, float thickness, float head) {
  draw->AddLine(a, b, colour, thickness);
  const float dx = b.x - a.x, dy = b.y - a.y, len = std::sqrt(dx * dx + dy * dy);
  if (len < 1e-3f) return;
  const float ux = dx / len, uy = dy / len;
  draw->AddTriangleFilled(b, ImVec2(b.x - head * ux + 0.5f * head * uy, b.y - head * uy - 0.5f * head * ux),
                          ImVec2(b.x - head * ux - 0.5f * head * uy, b.y - head * uy + 0.5f * head * ux), colour);
}

ImU32 Colour(const Rgb& c, float alpha = 1.0f) { return ImGui::ColorConvertFloat4ToU32(ImVec4(c.r, c.g, c.b, alpha)); }

// Green at no force to red at the device's largest.
ImU32 ForceColour(double f_N, double max_N) { return Colour(GreenToRed(max_N > 0 ? f_N / max_N : 0.0)); }

}  // namespace

void LiveWorkstation::DrawView() {
  State& s = *state_;
  if (view_clicks_.Changed()) texture_.Upload(view_clicks_.Picture());
  ImDrawList* draw = ImGui::GetBackgroundDrawList();
  const ImVec2 size(static_cast<float>(layout_.view_width), static_cast<float>(layout_.view_height));
  draw->AddImage(texture_.id(), ImVec2(0, 0), size);
  if (!s.have_tick) return;
  // The tool over the view: its shaft (20 mm up the tool's z), its tip coloured by the force sent,
  // and the support model's force as an arrow in the world (arrow_m_per_N).
  draw->PushClipRect(ImVec2(0, 0), size);
  const perception::PinholeCamera& cam = view_.camera.camera;
  const sim::TickRecord& rec = s.latest.record;
  const Vec3 tip = rec.tip_W;
  const Vec3 up = tip + 0.02 * rec.R_WT.col(2);
  const auto tip_px = perception::ProjectToPixel(cam, tip);
  const auto up_px = perception::ProjectToPixel(cam, up);
  const Vec3 tip_C = cam.X_WC.inverse() * tip;
  const double m_per_px = std::max(tip_C.z(), cam.near_m) / cam.intrinsics.fx;
  const float shaft_px = static_cast<float>(std::max(2.0, 2.0 * scenario_.tool.radius_m / m_per_px));
  if (tip_px && up_px) draw->AddLine(At(*tip_px), At(*up_px), IM_COL32(170, 175, 185, 230), shaft_px);
  const Vec3 F = s.latest.results[s.support].force_W;
  const double max_N = session_.profile().max_force_N;
  if (tip_px) {
    draw->AddCircleFilled(At(*tip_px), 0.5f * shaft_px + 2.0f, ForceColour(F.norm(), max_N));
    if (F.norm() > 1e-3) {
      const auto end_px = perception::ProjectToPixel(cam, tip + config_.arrow_m_per_N * F);
      if (end_px) Arrow(draw, At(*tip_px), At(*end_px), IM_COL32(255, 60, 40, 255), 4.0f, 14.0f);
    }
  }
  draw->PopClipRect();
}

void LiveWorkstation::DrawScene(bool wait_for_newest) {
  if (!scene_) return;
  State& s = *state_;
  const int n = layout_.scene_size;
  const float x0 = static_cast<float>(layout_.view_width + layout_.panel_width);
  // The next frame, at most every scene_period_s, of the latest tick.
  const Clock::time_point now = Clock::now();
  if (s.have_tick && (wait_for_newest ||
                      std::chrono::duration<double>(now - s.last_scene_request).count() >= config_.scene_period_s)) {
    s.last_scene_request = now;
    std::vector<bool> tinted(view_.tissue.objects.size(), false);
    for (std::size_t f = 0; f < s.tissue_fields.size(); ++f) {
      if (s.tissue_fields[f] >= 0 && session_.IsMarked(static_cast<int>(f))) {
        tinted[static_cast<std::size_t>(s.tissue_fields[f])] = true;
      }
    }
    haptics::Pose X_WT = haptics::Pose::Identity();
    X_WT.linear() = s.latest.record.R_WT;
    X_WT.translation() = s.latest.record.tip_W;
    scene_->Request(s.orbit.Camera(n, n), s.latest.record.q, X_WT, tinted);
  }
  // A screenshot shows the view of the latest tick: drawn now, however busy the machine.
  if (wait_for_newest && !scene_->WaitForNewest(kScreenshotSceneTimeout_s) && scene_->error().empty())
    Say("the 3D view drew no frame of the last tick within " + fmt::format("{:.0f}", kScreenshotSceneTimeout_s) +
        " s; the screenshot shows the one before");
  cv::Mat rgb;
  perception::PinholeCamera camera;
  if (scene_->TakeFrame(&rgb, &camera)) {
    scene_texture_.Upload(rgb);
    s.scene_camera = camera;
    s.have_scene = true;
  }
  ImDrawList* draw = ImGui::GetBackgroundDrawList();
  const ImVec2 lo(x0, 0), hi(x0 + static_cast<float>(n), static_cast<float>(n));
  // Over the newest frame in its camera, or before the first frame (a renderer slow to start, a
  // machine too busy for its idle thread) over the background in the camera asked for.
  if (s.have_scene) draw->AddImage(scene_texture_.id(), lo, hi);
  const perception::PinholeCamera camera_now = s.have_scene ? s.scene_camera : s.orbit.Camera(n, n);
  const auto at = [&](const Vec3& p_W) -> std::optional<ImVec2> {
    const auto px = perception::ProjectToPixel(camera_now, p_W);
    if (!px) return std::nullopt;
    return ImVec2(x0 + static_cast<float>(px->x()), static_cast<float>(px->y()));
  };
  draw->PushClipRect(lo, hi);
  // The support model's satellites, green (no penetration) to red (LiveSatellites::full_m); those
  // in contact larger.
  session_.TakeSatellites(s.satellites);
  const sim::LiveSatellites& sat = s.satellites;
  for (std::size_t j = 0; j < sat.count; ++j) {
    const double x = sat.penetration_m[j];
    if (const auto px = at(sat.p_W[j]))
      draw->AddCircleFilled(*px, x > 0 ? 3.5f : 2.0f, Colour(GreenToRed(x / sat.full_m)));
  }
  // The support model's force from the tip, as on the microscope's view.
  if (s.have_tick) {
    const Vec3 tip = s.latest.record.tip_W;
    const Vec3 F = s.latest.results[s.support].force_W;
    const auto tip_px = at(tip);
    const auto end_px = at(tip + config_.arrow_m_per_N * F);
    if (tip_px && end_px && F.norm() > 1e-3) Arrow(draw, *tip_px, *end_px, IM_COL32(255, 60, 40, 255), 4.0f, 14.0f);
  }
  draw->PopClipRect();
  ImGui::SetNextWindowPos(ImVec2(x0, static_cast<float>(n)));
  ImGui::SetNextWindowSize(ImVec2(static_cast<float>(n), static_cast<float>(layout_.window_height() - n)));
  ImGui::Begin("3D view", nullptr, kFixed);
  const std::string error = scene_->error();
  if (!error.empty()) {
    ImGui::TextWrapped("no 3D view: %s", error.c_str());
  } else {
    ImGui::TextWrapped(
        "the arm, the tissue (untouchable tinted), the tool, its satellites (green to red by penetration) and "
        "its force; left drag: orbit, right drag: pan, wheel: zoom");
    ImGui::Text("%lld frames drawn; distance %.0f mm", static_cast<long long>(scene_->frames()),
                s.orbit.distance_m * 1e3);
  }
  ImGui::End();
}

void LiveWorkstation::DrawPlot() {
  State& s = *state_;
  ImGui::SetNextWindowPos(ImVec2(0, static_cast<float>(layout_.view_height)));
  ImGui::SetNextWindowSize(ImVec2(static_cast<float>(layout_.view_width), static_cast<float>(layout_.plot_height)));
  ImGui::Begin("Force |F| of the plotted models", nullptr, kFixed);
  const ForceHistory& h = s.history;
  const float top = std::max(0.1f, 1.1f * h.max_N());
  std::vector<std::size_t> shown;
  for (std::size_t m = 0; m < s.plotted.size(); ++m) {
    if (s.plotted[m]) shown.push_back(m);
  }
  const float width = ImGui::GetContentRegionAvail().x;
  const float each =
      shown.empty()
          ? 0.0f
          : std::max(28.0f, (ImGui::GetContentRegionAvail().y - 4.0f) / static_cast<float>(shown.size()) - 4.0f);
  for (const std::size_t m : shown) {
    const std::string name(haptics::ToString(session_.models()[m]));
    const std::vector<float>& v = h.values(static_cast<int>(m));
    const float now = h.count() > 0 ? v[static_cast<std::size_t>((h.offset() + h.count() - 1) % h.samples())] : 0.0f;
    const std::string overlay = fmt::format("{}{}: {:.3f} N (0..{:.2f} N over {:g} s)", name,
                                            m == s.support ? " (to the device)" : "", now, top, h.span_s());
    ImGui::PushStyleColor(ImGuiCol_PlotLines, ModelColour(m));
    ImGui::PlotLines(("##" + name).c_str(), v.data(), h.count(), h.offset(), overlay.c_str(), 0.0f, top,
                     ImVec2(width, each));
    ImGui::PopStyleColor();
    // The contact events in the plot's window, as vertical marks (red: begins, grey: ends).
    const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
    const double t_end = h.newest_t_s(), t_begin = t_end - h.span_s() * h.count() / h.samples();
    ImDrawList* draw = ImGui::GetWindowDrawList();
    for (const ContactEvent& e : s.contacts.events()) {
      if (e.t_s < t_begin || e.t_s > t_end || t_end <= t_begin) continue;
      const float x = lo.x + static_cast<float>((e.t_s - t_begin) / (t_end - t_begin)) * (hi.x - lo.x);
      draw->AddLine(ImVec2(x, lo.y), ImVec2(x, hi.y),
                    e.begins ? IM_COL32(255, 70, 70, 255) : IM_COL32(150, 150, 150, 255), 2.0f);
    }
  }
  if (shown.empty()) ImGui::TextDisabled("No model plotted: tick one under Models.");
  ImGui::End();
}

void LiveWorkstation::DrawPanels() {
  State& s = *state_;
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(layout_.view_width), 0));
  ImGui::SetNextWindowSize(
      ImVec2(static_cast<float>(layout_.panel_width), static_cast<float>(layout_.window_height())));
  ImGui::Begin(("hapnav live: " + scenario_.file.stem().string()).c_str(), nullptr, kFixed);

  if (ImGui::CollapsingHeader("Models", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::TextDisabled("the force to the device (switch live), and the plotted ones");
    const std::vector<haptics::ForceModelKind>& models = session_.models();
    for (std::size_t m = 0; m < models.size(); ++m) {
      const std::string name(haptics::ToString(models[m]));
      ImGui::PushID(static_cast<int>(m));
      if (ImGui::RadioButton(name.c_str(), s.support == m)) SwitchSupport(m);
      ImGui::SameLine(200);
      bool plotted = s.plotted[m] != 0;
      if (ImGui::Checkbox("plot", &plotted)) s.plotted[m] = plotted ? 1 : 0;
      ImGui::PopID();
    }
  }
  if (ImGui::CollapsingHeader("Parameters", ImGuiTreeNodeFlags_DefaultOpen)) {
    // The scales change live (the link re-anchors where the tool is); the rest is fixed for the run.
    ImGui::SetNextItemWidth(200);
    ImGui::SliderFloat("motion scale", &s.motion_slider, 0.01f, 1.0f, "%.3f", ImGuiSliderFlags_Logarithmic);
    if (ImGui::IsItemDeactivatedAfterEdit()) SetScales(s.motion_slider, s.force_scale);
    ImGui::SetNextItemWidth(200);
    ImGui::SliderFloat("force scale", &s.force_slider, 0.0f, 5.0f, "%.2f");
    if (ImGui::IsItemDeactivatedAfterEdit()) SetScales(s.motion_scale, s.force_slider);
    // The aura and stiffness rebuild the models on release (this thread) and the loop swaps them in.
    ImGui::SetNextItemWidth(200);
    ImGui::SliderFloat("aura (mm)", &s.aura_slider_mm, 0.25f, 10.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
    if (ImGui::IsItemDeactivatedAfterEdit()) {
      sim::LiveModelParameters p = s.models_asked;
      p.aura_m = s.aura_slider_mm * 1e-3;
      SetModelParameters(p);
    }
    ImGui::SetNextItemWidth(200);
    ImGui::SliderFloat("stiffness (N/m)", &s.stiffness_slider, 10.0f, 5000.0f, "%.0f", ImGuiSliderFlags_Logarithmic);
    if (ImGui::IsItemDeactivatedAfterEdit()) {
      sim::LiveModelParameters p = s.models_asked;
      p.stiffness_N_per_m = s.stiffness_slider;
      SetModelParameters(p);
    }
    // The layout and margin rebuild the models the same way (the layout at once, the margin on release).
    static constexpr haptics::LayoutKind kLayouts[] = {haptics::LayoutKind::kCube26, haptics::LayoutKind::kRings,
                                                       haptics::LayoutKind::kFibonacci, haptics::LayoutKind::kSurface,
                                                       haptics::LayoutKind::kTip};
    ImGui::SetNextItemWidth(200);
    const std::string layout_now(haptics::ToString(s.models_asked.layout));
    if (ImGui::BeginCombo("layout", layout_now.c_str())) {
      for (const haptics::LayoutKind kind : kLayouts) {
        const std::string name(haptics::ToString(kind));
        if (ImGui::Selectable(name.c_str(), kind == s.models_asked.layout) && kind != s.models_asked.layout) {
          sim::LiveModelParameters p = s.models_asked;
          p.layout = kind;
          SetModelParameters(p);
        }
      }
      ImGui::EndCombo();
    }
    ImGui::SetNextItemWidth(200);
    ImGui::SliderFloat("margin (mm)", &s.margin_slider_mm, 0.0f,
                       static_cast<float>(sim::LiveSession::kMaxMargin_m * 1e3), "%.2f");
    if (ImGui::IsItemDeactivatedAfterEdit()) {
      sim::LiveModelParameters p = s.models_asked;
      p.margin_m = s.margin_slider_mm * 1e-3;
      SetModelParameters(p);
    }
    const sim::LiveModelParameters now = session_.model_parameters();
    ImGui::Text("models now: %s, aura %.2f mm, margin %.2f mm, %.0f N/m",
                std::string(haptics::ToString(now.layout)).c_str(), now.aura_m * 1e3, now.margin_m * 1e3,
                now.stiffness_N_per_m);
    ImGui::Text("mapping (as the scenario's) %s", scenario_.haptics.mapping.Describe().c_str());
    // The device profile, latency and passivity controller: the loop takes them at its next tick.
    const std::span<const haptics::DeviceProfile> profiles = haptics::DeviceProfiles();
    ImGui::SetNextItemWidth(200);
    if (ImGui::BeginCombo("device profile", profiles[static_cast<std::size_t>(s.profile_choice)].name.c_str())) {
      for (std::size_t i = 0; i < profiles.size(); ++i) {
        const std::string label = fmt::format("{} (max {:g} N)", profiles[i].name, profiles[i].max_force_N);
        if (ImGui::Selectable(label.c_str(), static_cast<int>(i) == s.profile_choice) &&
            static_cast<int>(i) != s.profile_choice) {
          s.profile_choice = static_cast<int>(i);
          SetProfile(profiles[i].name);
        }
      }
      ImGui::EndCombo();
    }
    if (!s.profile_refused.empty()) {
      ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 120, 100, 255));
      ImGui::TextWrapped("%s", s.profile_refused.c_str());
      ImGui::PopStyleColor();
    }
    ImGui::SetNextItemWidth(200);
    ImGui::SliderFloat("latency (ms, one way)", &s.latency_slider_ms, 0.0f,
                       static_cast<float>(session_.max_latency_s() * 1e3), "%.0f");
    if (ImGui::IsItemDeactivatedAfterEdit()) SetLatency(std::round(s.latency_slider_ms) * 1e-3);
    bool passivity = s.passivity;
    if (ImGui::Checkbox("passivity controller", &passivity)) SetPassivity(passivity);
    const sim::LiveDeviceTick& link = s.latest.device;
    ImGui::Text(
        "now: %s, max %.2f N; latency %d ms%s", session_.profile().name.c_str(), link.max_force_N, link.latency_ticks,
        link.latency_ticks != link.latency_target_ticks ? fmt::format(" -> {}", link.latency_target_ticks).c_str()
                                                        : "");
    ImGui::Text("passivity controller %s: weight %.2f, damping %.2f N s/m", link.passivity ? "on" : "off",
                link.passivity_weight, link.passivity_alpha);
  }
  if (ImGui::CollapsingHeader("Device", ImGuiTreeNodeFlags_DefaultOpen)) {
    const sim::LiveDeviceTick& d = s.latest.device;
    const std::string master = !config_.master.empty() ? config_.master : (mouse_ ? "mouse master" : "network device");
    ImGui::Text("%s on udp port %d: %s, gain %.2f", master.c_str(), session_.port(),
                std::string(sim::ToString(d.state)).c_str(), d.gain);
    ImGui::Text("handle [%.1f, %.1f, %.1f] mm (D)%s%s", d.p_DH_m.x() * 1e3, d.p_DH_m.y() * 1e3, d.p_DH_m.z() * 1e3,
                d.clutch ? ", clutch" : "", d.coag ? ", coag" : "");
    ImGui::Text("force sent [%.3f, %.3f, %.3f] N, |F| %.3f N", d.sent_force_N.x(), d.sent_force_N.y(),
                d.sent_force_N.z(), d.sent_force_N.norm());
    ImGui::Text("tool surface to the untouchable region %.3f mm", s.latest.record.tool_distance_m * 1e3);
    if (mouse_) {
      ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
      ImGui::TextWrapped("right drag: move in the view; wheel, page up/down: depth; space: clutch");
      ImGui::PopStyleColor();
    }
  }
  if (ImGui::CollapsingHeader("Haptic loop", ImGuiTreeNodeFlags_DefaultOpen)) {
    const sim::LoopTimingSummary& t = s.timing;
    if (s.have_timing) {
      ImGui::Text("period p50 %.3f ms, p99 %.3f ms, max %.3f ms", t.period_p50_s * 1e3, t.period_p99_s * 1e3,
                  t.period_max_s * 1e3);
      ImGui::Text("work p99 %.3f ms; %lld overruns, %lld periods skipped", t.work_p99_s * 1e3,
                  static_cast<long long>(t.overruns), static_cast<long long>(t.skipped_periods));
      ImGui::Text("%lld ticks in %.2f s; window %.0f frames/s", static_cast<long long>(t.ticks), t.wall_s, fps());
    } else {
      ImGui::TextDisabled("waiting for the first %lld ticks",
                          static_cast<long long>(sim::LiveSession::kTimingEveryTicks));
    }
  }
  if (ImGui::CollapsingHeader("Clicks and contacts", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::TextDisabled("left click on the view marks or releases the object behind it");
    for (const std::string& line : s.messages) ImGui::TextWrapped("%s", line.c_str());
  }
  ImGui::End();
}

}  // namespace hapnav::apps
