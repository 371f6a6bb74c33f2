#include "sim/live/recorded_hand.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sim/common/input_error.h"

namespace hapnav::sim {
namespace {

namespace fs = std::filesystem;

constexpr const char* kHeader =
    "t,wall,late,px,py,pz,qx,qy,qz,qw,vx,vy,vz,clutch,coag,fx,fy,fz,gain,state,answers,state_age,refused\n";

// A recording's folder with `device` as its device.csv.
fs::path Recording(const std::string& name, const std::string& device) {
  const fs::path dir = fs::path(testing::TempDir()) / ("recorded_hand_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "device.csv") << device;
  return dir;
}

RecordedHand Load(const fs::path& dir) { return LoadRecordedHand(dir, 1.0, 10.0); }

// The message of loading `dir`, which must be refused.
std::string Refusal(const fs::path& dir) {
  try {
    Load(dir);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << dir << " was accepted";
  return {};
}

TEST(RecordedHand, ReadsTheHandOfEachTickAsDeviceCsvHasIt) {
  const fs::path dir = Recording("ok", std::string(kHeader) +
                                           "0.001,0,0,0,0,0,0,0,0,1,0,0,0,0,0,0,0,0,0,DISABLED,0,,0\n"
                                           "0.002,0,0,0.001,-0.002,0.003,0,0,0.7071068,0.7071068,0.1,0,-0.1,1,0,0,0,0,"
                                           "1,ENABLED,3,0.0001,0\r\n"
                                           "0.003,0,0,0.002,0,0,0,0,0,1,0,0,0,0,1,0,0,0,1,ENABLED,4,0.0001,0\n");
  const RecordedHand hand = Load(dir);
  ASSERT_EQ(hand.rows.size(), 3u);
  EXPECT_EQ(hand.file, dir / "device.csv");
  const RecordedHandRow& r = hand.rows[1];
  EXPECT_EQ(r.t_s, 0.002);
  EXPECT_EQ(r.p_DH_m, haptics::Vec3(0.001, -0.002, 0.003));
  EXPECT_NEAR(r.q_DH.norm(), 1.0, 1e-15);  // normalised
  EXPECT_NEAR(r.q_DH.z(), std::sqrt(0.5), 1e-7);
  EXPECT_EQ(r.v_DH_m_per_s, haptics::Vec3(0.1, 0, -0.1));
  EXPECT_TRUE(r.clutch);
  EXPECT_FALSE(r.coag);
  EXPECT_TRUE(hand.rows[2].coag);
  // Three ticks of 1 ms from the first's start.
  EXPECT_NEAR(hand.duration_s(1e-3), 0.003, 1e-15);
  // The last row at or before t; the first before it; searched onwards from a hint.
  EXPECT_EQ(hand.IndexAt(0.0), 0u);
  EXPECT_EQ(hand.IndexAt(0.002), 1u);
  EXPECT_EQ(hand.IndexAt(0.0025, 1), 1u);
  EXPECT_EQ(hand.IndexAt(10.0, 1), 2u);
  EXPECT_EQ(hand.IndexAt(0.001, 2), 0u);  // a hint past t starts over
}

TEST(RecordedHand, AHandAtTheBridgesBoundReadsBackAtIt) {
  // 9 significant digits: 10 m/s may print as 10.0000001 (within 1e-8); 10.000001 is beyond.
  const std::string header = "t,px,py,pz,qx,qy,qz,qw,vx,vy,vz,clutch,coag\n";
  const RecordedHand hand = Load(Recording("bound", header + "0.001,0,0,1.000000005,0,0,0,1,10.0000001,0,0,0,0\n"));
  EXPECT_EQ(hand.rows[0].v_DH_m_per_s.norm(), 10.0);
  EXPECT_EQ(hand.rows[0].p_DH_m.norm(), 1.0);
  EXPECT_NE(Refusal(Recording("beyond", header + "0.001,0,0,0,0,0,0,1,10.000001,0,0,0,0\n")).find(":2:21: vx"),
            std::string::npos);
}

TEST(RecordedHand, TakesTheColumnsByNameInAnyOrder) {
  const RecordedHand hand =
      Load(Recording("order", "coag,clutch,vz,vy,vx,qw,qz,qy,qx,pz,py,px,t,extra\n0,1,0,0,0,1,0,0,0,0.5,0,0,2.5,x\n"));
  ASSERT_EQ(hand.rows.size(), 1u);
  EXPECT_EQ(hand.rows[0].t_s, 2.5);
  EXPECT_EQ(hand.rows[0].p_DH_m.z(), 0.5);
  EXPECT_TRUE(hand.rows[0].clutch);
}

TEST(RecordedHand, RefusesWhatCannotBeReplayedNamingFileLineAndColumn) {
  const std::string good = "0.001,0,0,0,0,0,0,0,0,1,0,0,0,0,0,0,0,0,0,DISABLED,0,,0\n";
  const auto file = [](const std::string& name) {
    return (fs::path(testing::TempDir()) / ("recorded_hand_" + name) / "device.csv").string();
  };
  // Not a folder; no device.csv in it.
  const fs::path nowhere = fs::path(testing::TempDir()) / "recorded_hand_nowhere";
  fs::remove_all(nowhere);
  EXPECT_NE(Refusal(nowhere).find("not a directory"), std::string::npos);
  const fs::path empty_dir = Recording("empty_dir", "");
  fs::remove(empty_dir / "device.csv");
  EXPECT_NE(Refusal(empty_dir).find(file("empty_dir") + ": no such file"), std::string::npos);
  // Each file's device.csv and what its refusal must say after the file's name: the line, the
  // column (1-based, of the field: "0.002,0,0," is 10 characters before px's) and the column's name.
  struct Case {
    std::string name, device, says;
  };
  const std::string row = "0.002,0,0,0,0,0,0,0,0,1,0,0,0,0,0,0,0,0,0,DISABLED,0,,0\n";
  const auto with = [&row](std::size_t column, const std::string& value) {
    std::string r = row;  // the field starting at 1-based `column` replaced
    const std::size_t at = column - 1, end = r.find(',', at);
    return r.replace(at, end - at, value);
  };
  const std::vector<Case> cases = {
      {"empty", "", ":1:1: empty"},
      {"no_clutch", "t,px,py,pz,qx,qy,qz,qw,vx,vy,vz,coag\n", ":1:1: clutch: missing column"},
      {"header_only", kHeader, ":2:1: no rows"},
      {"short", kHeader + good + "0.002,0,0\n", ":3:1: 3 fields, the header has 23"},
      {"bad_qy", kHeader + good + with(19, "zz"), ":3:19: qy: 'zz' is not a finite number"},
      {"nan_px", kHeader + good + with(11, "nan"), ":3:11: px: 'nan' is not a finite number"},
      {"button", kHeader + good + with(31, "2"), ":3:31: clutch: '2': a button is 0 or 1"},
      {"repeat", kHeader + good + good, ":3:1: t: t 0.001 is not after"},
      {"q2", kHeader + good + with(23, "2"), ":3:17: qx: the quaternion's norm is 2"},
      {"far", kHeader + good + with(11, "2"), ":3:11: px: the handle 2 m from D's origin"},
      {"fast", kHeader + good + with(25, "20"), ":3:25: vx: the handle's speed 20 m/s"},
  };
  for (const Case& c : cases) {
    const std::string message = Refusal(Recording(c.name, c.device));
    EXPECT_EQ(message.find(file(c.name) + c.says), 0u) << c.name << ": " << message;
  }
}

}  // namespace
}  // namespace hapnav::sim
