#include "apps/live/live_script.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sim/common/config_error.h"

namespace hapnav::apps {
namespace {

std::filesystem::path Write(const std::string& name, const std::string& text) {
  const std::filesystem::path path = std::filesystem::path(testing::TempDir()) / name;
  std::ofstream(path) << text;
  return path;
}

// One file per test: ctest runs the tests of this file at once.
LiveScript Load(const std::string& text) {
  return LoadLiveScript(
      Write(std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) + "_script.yaml", text));
}

// The error's message for a bad script: it must name the file, the line and the key.
std::string ErrorOf(const std::string& text) {
  try {
    Load(text);
  } catch (const sim::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(LiveScript, ReadsEveryActionAndSortsByTimeKeepingFileOrderAmongEqualTimes) {
  const LiveScript s = Load(
      "events:\n"
      "  - {t: 2, key: space}\n"
      "  - {t: 0.5, click: [400, 216]}\n"
      "  - {t: 1, move: [10, 20]}\n"
      "  - {t: 1, press: right}\n"
      "  - {t: 1.5, release: right}\n"
      "  - {t: 1.5, scroll: -2.5}\n"
      "  - {t: 3, key_down: page_down}\n"
      "  - {t: 3.5, key_up: page_down}\n"
      "  - {t: 4, support: sum}\n");
  ASSERT_EQ(s.events.size(), 9u);
  EXPECT_EQ(s.events[0].action, ScriptAction::kClick);
  EXPECT_EQ(s.events[0].u, 400);
  EXPECT_EQ(s.events[0].v, 216);
  EXPECT_EQ(s.events[1].action, ScriptAction::kMove);  // t = 1, first in the file
  EXPECT_EQ(s.events[2].action, ScriptAction::kPress);
  EXPECT_EQ(s.events[2].button, 1);
  EXPECT_EQ(s.events[3].action, ScriptAction::kRelease);
  EXPECT_EQ(s.events[4].scroll, -2.5);
  EXPECT_EQ(s.events[5].action, ScriptAction::kKeyTap);
  EXPECT_EQ(s.events[5].name, "space");
  EXPECT_EQ(s.events[8].name, "sum");
  EXPECT_EQ(s.events[0].place.line, 3);  // where the click stands in the file
}

TEST(LiveScript, BadEventsNameTheFileLineAndKey) {
  struct Case {
    const char* text;
    const char* needle;
  };
  for (const Case& c :
       {Case{"events:\n  - {click: [1, 2]}\n", "_script.yaml:2:"},
        Case{"events:\n  - {t: 1, move: [1, 2], click: [1, 2]}\n", "one action per event"},
        Case{"events:\n  - {t: 1, key: hyper}\n", "events[0].key: unknown key 'hyper'"},
        Case{"events:\n  - {t: 1, press: middle}\n", "expected left or right"},
        Case{"events:\n  - {t: -0.1, move: [1, 2]}\n", "events[0].t: must be >= 0"},
        Case{"events:\n  - {t: .nan, move: [1, 2]}\n", "events[0].t"},
        Case{"events:\n  - {t: 1}\n", "expected one action"},
        Case{"events:\n  - {t: 1, move: [1, 2], at: 3}\n", "unknown key"},
        Case{"events:\n  - {t: 1, move: [1, 2]}\nspeed: 2\n", "_script.yaml:3:"},
        Case{"events:\n  - {t: 1, motion_scale: 0}\n", "events[0].motion_scale: must be in (0, 1]"},
        Case{"events:\n  - {t: 1, force_scale: 101}\n", "events[0].force_scale: must be in [0, 100]"},
        Case{"events:\n  - {t: 1, aura: 0}\n", "events[0].aura: must be in (0, 0.01]"},
        Case{"events:\n  - {t: 1, stiffness: 20000}\n", "events[0].stiffness: must be in (0, 10000]"},
        Case{"events:\n  - {t: 1, layout: hexagon}\n", "events[0].layout: unknown layout 'hexagon'"},
        Case{"events:\n  - {t: 1, margin: -0.0001}\n", "events[0].margin: must be in [0, 0.005]"},
        Case{"events:\n  - {t: 1, margin: .inf}\n", "events[0].margin: must be a finite number"},
        Case{"events:\n  - {t: 1, profile: phantom}\n", "events[0].profile: FindDeviceProfile: unknown"},
        Case{"events:\n  - {t: 1, latency: 0.5}\n", "events[0].latency: must be in [0, 0.2]"},
        Case{"events:\n  - {t: 1, latency: -0.01}\n", "events[0].latency: must be in [0, 0.2]"},
        Case{"events:\n  - {t: 1, latency: .nan}\n", "events[0].latency: must be a finite number"},
        Case{"events:\n  - {t: 1, passivity: maybe}\n", "events[0].passivity: expected on or off"},
        Case{"events:\n  - {t: 1, passivity: on, latency: 0}\n", "one action per event"},
        Case{"event: []\n", "events: missing"}}) {
    const std::string message = ErrorOf(c.text);
    EXPECT_NE(message.find("script.yaml:"), std::string::npos) << c.text << " -> " << message;
    EXPECT_NE(message.find(c.needle), std::string::npos) << c.text << " -> " << message;
  }
}

TEST(LiveScript, KeysAreTheNamedOnesLettersAndDigits) {
  for (const char* k : {"space", "escape", "page_up", "page_down", "a", "z", "0", "9"})
    EXPECT_TRUE(IsScriptKey(k)) << k;
  for (const char* k : {"", "A", "shift", "ab", "-"}) EXPECT_FALSE(IsScriptKey(k)) << k;
}

TEST(ScriptPlayer, EachPressAndReleaseGetsAFrameOfItsOwn) {
  const LiveScript s = Load(
      "events:\n"
      "  - {t: 0.1, move: [5, 6]}\n"
      "  - {t: 0.1, click: [7, 8]}\n"
      "  - {t: 0.1, scroll: 2}\n"
      "  - {t: 0.5, key: space}\n");
  ScriptPlayer p(s);
  EXPECT_FALSE(p.Advance(0.0).has_pointer);  // nothing due yet
  // Frame 1: the move and the click's press (then it stops: the press changed a button).
  const ScriptInput& a = p.Advance(0.2);
  EXPECT_TRUE(a.has_pointer);
  EXPECT_DOUBLE_EQ(a.u, 7.5);  // the pixel's centre
  EXPECT_DOUBLE_EQ(a.v, 8.5);
  EXPECT_TRUE(a.buttons[0]);
  EXPECT_EQ(a.scroll, 0.0);
  // Frame 2: the click's release alone; frame 3: the scroll due since 0.1 s, for that frame only.
  EXPECT_FALSE(p.Advance(0.21).buttons[0]);
  EXPECT_EQ(p.Advance(0.22).scroll, 2.0);
  EXPECT_EQ(p.Advance(0.23).scroll, 0.0);
  // The key tap: held for one frame, then let go.
  EXPECT_TRUE(p.Advance(0.5).KeyDown("space"));
  EXPECT_FALSE(p.finished());
  EXPECT_FALSE(p.Advance(0.52).KeyDown("space"));
  EXPECT_TRUE(p.finished());
}

TEST(ScriptPlayer, HeldKeysAndButtonsStayUntilReleased) {
  const LiveScript s = Load(
      "events:\n"
      "  - {t: 0, key_down: space}\n"
      "  - {t: 0, press: right}\n"
      "  - {t: 1, release: right}\n"
      "  - {t: 1, key_up: space}\n"
      "  - {t: 2, support: sum}\n"
      "  - {t: 2, plot: vps10}\n"
      "  - {t: 3, motion_scale: 0.5}\n"
      "  - {t: 3, force_scale: 2}\n"
      "  - {t: 4, aura: 0.003}\n"
      "  - {t: 4, stiffness: 500}\n");
  ScriptPlayer p(s);
  EXPECT_TRUE(p.Advance(0.0).KeyDown("space"));
  EXPECT_TRUE(p.Advance(0.5).buttons[1]);
  EXPECT_TRUE(p.Advance(0.9).KeyDown("space"));
  EXPECT_TRUE(p.Advance(0.9).buttons[1]);
  EXPECT_FALSE(p.Advance(1.0).buttons[1]);
  EXPECT_FALSE(p.Advance(1.01).KeyDown("space"));
  const ScriptInput& last = p.Advance(2.0);
  ASSERT_EQ(last.supports.size(), 1u);
  EXPECT_EQ(last.supports[0], "sum");
  ASSERT_EQ(last.plots.size(), 1u);
  EXPECT_EQ(last.plots[0], "vps10");
  EXPECT_TRUE(p.Advance(2.1).supports.empty());
  EXPECT_TRUE(p.Advance(2.2).plots.empty());
  const ScriptInput& scales = p.Advance(3.0);
  EXPECT_EQ(scales.motion_scale, 0.5);
  EXPECT_EQ(scales.force_scale, 2.0);
  EXPECT_FALSE(p.Advance(3.1).motion_scale.has_value());
  const ScriptInput& models = p.Advance(4.0);
  EXPECT_EQ(models.aura_m, 0.003);
  EXPECT_EQ(models.stiffness_N_per_m, 500.0);
  EXPECT_FALSE(p.Advance(4.1).aura_m.has_value());
  EXPECT_FALSE(p.Advance(4.2).stiffness_N_per_m.has_value());
}

TEST(ScriptPlayer, PlaysTheLayoutMarginProfileLatencyAndPassivityEvents) {
  const LiveScript s = Load(
      "events:\n"
      "  - {t: 1, layout: tip}\n"
      "  - {t: 1, margin: 0.0002}\n"
      "  - {t: 2, profile: desktop}\n"
      "  - {t: 2, latency: 0.02}\n"
      "  - {t: 2, passivity: on}\n"
      "  - {t: 3, passivity: off}\n");
  ASSERT_EQ(s.events.size(), 6u);
  EXPECT_EQ(s.events[0].action, ScriptAction::kLayout);
  EXPECT_EQ(s.events[4].action, ScriptAction::kPassivity);
  EXPECT_TRUE(s.events[4].on);
  EXPECT_FALSE(s.events[5].on);
  ScriptPlayer p(s);
  EXPECT_FALSE(p.Advance(0.5).layout.has_value());
  const ScriptInput& models = p.Advance(1.0);
  EXPECT_EQ(models.layout, "tip");
  EXPECT_EQ(models.margin_m, 0.0002);
  const ScriptInput& link = p.Advance(2.0);
  EXPECT_FALSE(link.layout.has_value());
  EXPECT_EQ(link.profile, "desktop");
  EXPECT_EQ(link.latency_s, 0.02);
  EXPECT_EQ(link.passivity, true);
  const ScriptInput& off = p.Advance(3.0);
  EXPECT_FALSE(off.profile.has_value());
  EXPECT_FALSE(off.latency_s.has_value());
  EXPECT_EQ(off.passivity, false);
  EXPECT_TRUE(p.finished());
}

}  // namespace
}  // namespace hapnav::apps
