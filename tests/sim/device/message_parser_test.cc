#include "sim/device/message_parser.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "sim/device/device_messages.h"

namespace hapnav::sim {
namespace {

using haptics::Vec3;

// A state every field of which differs from the defaults, with numbers that are not short in
// decimal (so the shortest round-trip form is exercised).
DeviceStateMessage SampleState() {
  DeviceStateMessage m;
  m.seq = 123456789012345ULL;
  m.t_s = 12.000123456789;
  m.p_DH_m = Vec3(0.0123456789, -0.0312, 1.0 / 3.0 * 0.1);
  m.q_DH = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vec3(1, -2, 0.5).normalized()));
  m.v_DH_m_per_s = Vec3(-0.025, 1e-9, 0.0);
  m.clutch = true;
  m.coag = false;
  return m;
}

std::string Encode(const DeviceStateMessage& m) {
  std::array<char, kMaxDatagramBytes> buffer{};
  const std::size_t n = EncodeDeviceState(m, buffer);
  EXPECT_GT(n, 0u);
  return std::string(buffer.data(), n);
}

const char* kGood = R"({"seq":7,"t":0.5,"measured_cp":{"position":[0.01,0.02,-0.03],"orientation":[0,0,0,1]},)"
                    R"("measured_cv":[0.1,0,0],"buttons":{"clutch":false,"coag":true}})";

Refusal Parse(const std::string& text, RefusalDetail* detail = nullptr) {
  DeviceStateMessage m;
  RefusalDetail why;
  const Refusal r = ParseDeviceState(text, m, why);
  if (detail) *detail = why;
  if (r != Refusal::kNone) {
    EXPECT_FALSE(why.text().empty()) << "a refusal without its reason: " << text;
  }
  return r;
}

// `kGood` with the first occurrence of `from` replaced by `to`.
std::string Edited(const std::string& from, const std::string& to) {
  std::string s = kGood;
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(DeviceMessages, StateRoundTripsBitForBit) {
  const DeviceStateMessage m = SampleState();
  const std::string text = Encode(m);
  DeviceStateMessage back;
  RefusalDetail why;
  ASSERT_EQ(ParseDeviceState(text, back, why), Refusal::kNone) << why.text() << "\n" << text;
  EXPECT_EQ(back.seq, m.seq);
  EXPECT_EQ(back.t_s, m.t_s);  // to_chars' shortest form reads back to the same double
  EXPECT_EQ(back.p_DH_m, m.p_DH_m);
  EXPECT_EQ(back.v_DH_m_per_s, m.v_DH_m_per_s);
  EXPECT_EQ(back.clutch, m.clutch);
  EXPECT_EQ(back.coag, m.coag);
  // The quaternion is divided by its norm after parsing; the norm of a unit double quaternion is
  // 1 within a few ε, so each component moves by ≤ 4ε.
  EXPECT_LT((back.q_DH.coeffs() - m.q_DH.coeffs()).cwiseAbs().maxCoeff(), 4 * std::numeric_limits<double>::epsilon());
}

TEST(DeviceMessages, CommandRoundTripsAndFitsTheDatagram) {
  DeviceCommandMessage m;
  m.seq = 99;
  m.t_s = 3.0000001;
  m.answers = 98;
  m.answers_t_s = 2.9999;
  m.force_N = Vec3(-1.25, 0.333333333333, 3.3);
  m.operating_state = BridgeState::kRamping;
  m.gain = 0.42;
  std::array<char, kMaxDatagramBytes> buffer{};
  const std::size_t n = EncodeDeviceCommand(m, buffer);
  ASSERT_GT(n, 0u);
  DeviceCommandMessage back;
  RefusalDetail why;
  ASSERT_EQ(ParseDeviceCommand(std::string_view(buffer.data(), n), back, why), Refusal::kNone) << why.text();
  EXPECT_EQ(back.seq, m.seq);
  EXPECT_EQ(back.t_s, m.t_s);
  EXPECT_EQ(back.answers, m.answers);
  EXPECT_EQ(back.answers_t_s, m.answers_t_s);
  EXPECT_EQ(back.force_N, m.force_N);
  EXPECT_EQ(back.operating_state, m.operating_state);
  EXPECT_EQ(back.gain, m.gain);
  for (BridgeState s : {BridgeState::kDisabled, BridgeState::kEnabled, BridgeState::kFault}) {
    m.operating_state = s;
    const std::size_t k = EncodeDeviceCommand(m, buffer);
    ASSERT_EQ(ParseDeviceCommand(std::string_view(buffer.data(), k), back, why), Refusal::kNone);
    EXPECT_EQ(back.operating_state, s);
  }
}

TEST(DeviceMessages, EncodingRefusesABufferTooSmall) {
  std::array<char, 40> small{};
  EXPECT_EQ(EncodeDeviceState(SampleState(), small), 0u);
  EXPECT_EQ(EncodeDeviceCommand(DeviceCommandMessage{}, small), 0u);
}

TEST(DeviceMessages, FieldOrderAndWhitespaceAreFree) {
  const std::string text =
      " {\n \"buttons\" : { \"coag\" : true , \"clutch\" : false } ,\t\"measured_cv\":[ 0.1 , 0 , 0 ],"
      "\"measured_cp\":{\"orientation\":[0,0,0,1],\"position\":[1e-2,2E-2,-3.0e-2]},\"t\":0.5,\"seq\":7}\r\n";
  DeviceStateMessage m;
  RefusalDetail why;
  ASSERT_EQ(ParseDeviceState(text, m, why), Refusal::kNone) << why.text();
  EXPECT_EQ(m.seq, 7u);
  EXPECT_EQ(m.p_DH_m, Vec3(0.01, 0.02, -0.03));
  EXPECT_TRUE(m.coag);
  EXPECT_FALSE(m.clutch);
}

TEST(DeviceMessages, TheQuaternionIsInRosOrderAndNormalised) {
  // [x, y, z, w] = a quarter turn about z, slightly off unit length (within the tolerance).
  const double s = std::sqrt(0.5) * (1 + 5e-5);
  DeviceStateMessage m;
  RefusalDetail why;
  const std::string text =
      Edited("[0,0,0,1]", "[0," + std::to_string(0) + "," + std::to_string(s) + "," + std::to_string(s) + "]");
  ASSERT_EQ(ParseDeviceState(text, m, why), Refusal::kNone) << why.text();
  EXPECT_NEAR(m.q_DH.norm(), 1.0, 1e-15);
  const Vec3 x = m.q_DH * Vec3::UnitX();
  EXPECT_LT((x - Vec3::UnitY()).norm(), 1e-6);  // to_string's six decimals: 1e-6
}

TEST(DeviceMessages, TheExamplesOfDocsDeviceMdParse) {
  // docs/device.md, "The message contract": both examples as printed there.
  const std::string state = R"({"seq": 1042, "t": 1.0417,
 "measured_cp": {"position": [0.0012, -0.0031, -0.0204], "orientation": [0, 0, 0, 1]},
 "measured_cv": [0.0, 0.0, -0.025],
 "buttons": {"clutch": false, "coag": false}})";
  const std::string command = R"({"seq": 977, "t": 1.0433, "answers": 1042, "answers_t": 1.0417,
 "servo_cf": {"force": [0.0, 0.0, 0.8731], "torque": [0, 0, 0]},
 "operating_state": "ENABLED", "gain": 1})";
  DeviceStateMessage m;
  DeviceCommandMessage c;
  RefusalDetail why;
  ASSERT_EQ(ParseDeviceState(state, m, why), Refusal::kNone) << why.text();
  EXPECT_EQ(m.seq, 1042u);
  EXPECT_EQ(m.v_DH_m_per_s.z(), -0.025);
  ASSERT_EQ(ParseDeviceCommand(command, c, why), Refusal::kNone) << why.text();
  EXPECT_EQ(c.answers, 1042u);
  EXPECT_EQ(c.force_N.z(), 0.8731);
}

TEST(DeviceMessages, NonFiniteNumbersAreRefused) {
  for (const char* bad : {"NaN", "Infinity", "-Infinity", "nan", "inf", "1e999", "-1e400"}) {
    RefusalDetail why;
    EXPECT_EQ(Parse(Edited("0.01", bad), &why), Refusal::kNonFinite) << bad;
    EXPECT_NE(why.text().find("measured_cp.position"), std::string_view::npos) << why.text();
    EXPECT_EQ(Parse(Edited("\"t\":0.5", std::string("\"t\":") + bad)), Refusal::kNonFinite) << bad;
  }
}

TEST(DeviceMessages, EveryMissingFieldIsRefusedByName) {
  const std::pair<const char*, const char*> cases[] = {
      {R"("seq":7,)", "seq"},
      {R"("t":0.5,)", "t"},
      {R"("measured_cv":[0.1,0,0],)", "measured_cv"},
      {R"(,"orientation":[0,0,0,1])", "measured_cp.orientation"},
      {R"("position":[0.01,0.02,-0.03],)", "measured_cp.position"},
      {R"("clutch":false,)", "buttons.clutch"},
      {R"(,"buttons":{"clutch":false,"coag":true})", "buttons"},
  };
  for (const auto& [cut, name] : cases) {
    RefusalDetail why;
    EXPECT_EQ(Parse(Edited(cut, "")), Refusal::kMissingField) << cut;
    Parse(Edited(cut, ""), &why);
    EXPECT_NE(why.text().find(name), std::string_view::npos) << why.text();
  }
}

TEST(DeviceMessages, ExtraAndDuplicateFieldsAreRefused) {
  EXPECT_EQ(Parse(Edited(R"("seq":7,)", R"("seq":7,"extra":1,)")), Refusal::kUnknownField);
  EXPECT_EQ(Parse(Edited(R"("coag":true)", R"("coag":true,"estop":false)")), Refusal::kUnknownField);
  EXPECT_EQ(Parse(Edited(R"("orientation")", R"("velocity":[0,0,0],"orientation")")), Refusal::kUnknownField);
  EXPECT_EQ(Parse(Edited("\"seq\"", "\"Seq\"")), Refusal::kUnknownField);  // names are case-sensitive
  EXPECT_EQ(Parse(Edited(R"("t":0.5,)", R"("t":0.5,"t":0.6,)")), Refusal::kDuplicateField);
  EXPECT_EQ(Parse(Edited(R"("clutch":false,)", R"("clutch":false,"clutch":true,)")), Refusal::kDuplicateField);
}

TEST(DeviceMessages, AQuaternionThatIsNotUnitIsRefused) {
  for (const char* q : {"[0,0,0,0.5]", "[0,0,0,0]", "[1,1,1,1]", "[0,0,0,1.001]"}) {
    RefusalDetail why;
    EXPECT_EQ(Parse(Edited("[0,0,0,1]", q), &why), Refusal::kBadQuaternion) << q;
    EXPECT_NE(why.text().find("norm"), std::string_view::npos);
  }
  // Within kQuaternionNormTolerance (1e-4): a float32 quaternion printed to six digits passes.
  EXPECT_EQ(Parse(Edited("[0,0,0,1]", "[0,0,0,1.00005]")), Refusal::kNone);
  EXPECT_EQ(Parse(Edited("[0,0,0,1]", "[0,0,0,-1]")), Refusal::kNone);  // −q is the same rotation
}

TEST(DeviceMessages, OversizeIsRefusedBeforeParsing) {
  std::string big = kGood;
  big.insert(big.size() - 1, std::string(kMaxDatagramBytes, ' '));  // valid JSON, too long
  RefusalDetail why;
  EXPECT_EQ(Parse(big, &why), Refusal::kOversize);
  EXPECT_NE(why.text().find("1024"), std::string_view::npos) << why.text();
  std::string fits = kGood;
  fits.insert(fits.size() - 1, std::string(kMaxDatagramBytes - fits.size(), ' '));
  ASSERT_EQ(fits.size(), kMaxDatagramBytes);
  EXPECT_EQ(Parse(fits), Refusal::kNone);
}

TEST(DeviceMessages, GarbageIsASyntaxRefusal) {
  const std::string truncated = std::string(kGood).substr(0, 60);
  const std::string binary("\x00\xff\x13\x37", 4);
  for (const std::string& bad :
       {std::string(), std::string("   "), binary, truncated, std::string("[1,2,3]"), std::string(kGood) + "x",
        std::string(kGood) + std::string(kGood), Edited(R"("seq":7,)", R"("seq":7)"), Edited(":0.5", "0.5"),
        Edited("0.01", "01"), Edited("0.01", ".5"), Edited("0.01", "1."), Edited("0.01", "1e"), Edited("0.01", "+1"),
        Edited("\"t\"", "t"), Edited("\"t\"", "\"t\\u0074\"")}) {
    EXPECT_EQ(Parse(bad), Refusal::kSyntax) << bad;
  }
}

TEST(DeviceMessages, WrongTypesAreRefused) {
  EXPECT_EQ(Parse(Edited("0.01", "\"0.01\"")), Refusal::kWrongType);
  EXPECT_EQ(Parse(Edited("[0.01,0.02,-0.03]", "[0.01,0.02]")), Refusal::kWrongType);
  EXPECT_EQ(Parse(Edited("[0.01,0.02,-0.03]", "[0.01,0.02,-0.03,0]")), Refusal::kWrongType);
  EXPECT_EQ(Parse(Edited("[0.01,0.02,-0.03]", "[]")), Refusal::kWrongType);
  EXPECT_EQ(Parse(Edited("[0.01,0.02,-0.03]", "0.01")), Refusal::kWrongType);
  EXPECT_EQ(Parse(Edited("\"clutch\":false", "\"clutch\":0")), Refusal::kWrongType);
  EXPECT_EQ(Parse(Edited("\"clutch\":false", "\"clutch\":null")), Refusal::kWrongType);
  EXPECT_EQ(Parse(Edited("\"seq\":7", "\"seq\":7.5")), Refusal::kWrongType);
  EXPECT_EQ(Parse(Edited("\"seq\":7", "\"seq\":-7")), Refusal::kWrongType);
  EXPECT_EQ(Parse(Edited("\"seq\":7", "\"seq\":7e3")), Refusal::kWrongType);
  EXPECT_EQ(Parse(Edited("\"seq\":7", "\"seq\":9007199254740994")), Refusal::kOutOfRange);  // 2^53 + 2
  EXPECT_EQ(Parse(Edited("{\"position\"", "[{\"position\"")), Refusal::kWrongType);
}

TEST(DeviceMessages, CommandsAreCheckedAsStrictly) {
  const std::string good =
      R"({"seq":1,"t":0.1,"answers":3,"answers_t":0.09,"servo_cf":{"force":[0,0,1],"torque":[0,0,0]},)"
      R"("operating_state":"ENABLED","gain":1})";
  DeviceCommandMessage m;
  RefusalDetail why;
  ASSERT_EQ(ParseDeviceCommand(good, m, why), Refusal::kNone) << why.text();
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    return s.replace(s.find(from), from.size(), to);
  };
  EXPECT_EQ(ParseDeviceCommand(with("ENABLED", "ON"), m, why), Refusal::kOutOfRange);
  EXPECT_EQ(ParseDeviceCommand(with("\"gain\":1", "\"gain\":1.5"), m, why), Refusal::kOutOfRange);
  EXPECT_EQ(ParseDeviceCommand(with("[0,0,0]", "[0,0.1,0]"), m, why), Refusal::kOutOfRange);
  EXPECT_EQ(ParseDeviceCommand(with("[0,0,1]", "[0,NaN,1]"), m, why), Refusal::kNonFinite);
  EXPECT_EQ(ParseDeviceCommand(with(",\"gain\":1", ""), m, why), Refusal::kMissingField);
}

}  // namespace
}  // namespace hapnav::sim
