#include "sim/common/name_match.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace hapnav::sim {
namespace {

using Kind = NameMatch::Kind;

const std::vector<std::string> kNames = {"facial_nerve", "Vessel", "vessel", "Tumour core", "brainstem", "Ödem"};

TEST(NameMatchTest, AnExactNameWinsOverNamesEqualIgnoringCase) {
  const NameMatch m = MatchName("vessel", kNames);
  EXPECT_EQ(m.kind, Kind::kExact);
  EXPECT_EQ(m.index, 2u);
  EXPECT_EQ(MatchName("Vessel", kNames).index, 1u);
}

TEST(NameMatchTest, ANameEqualToOneIgnoringCaseMatchesIt) {
  for (const char* name : {"Facial_Nerve", "FACIAL_NERVE", "facial_NERVE"}) {
    const NameMatch m = MatchName(name, kNames);
    EXPECT_EQ(m.kind, Kind::kIgnoringCase) << name;
    EXPECT_EQ(m.index, 0u) << name;
  }
  EXPECT_EQ(MatchName("tumour CORE", kNames).index, 3u);
}

TEST(NameMatchTest, ANameEqualToSeveralIgnoringCaseIsAmbiguousListingThem) {
  const NameMatch m = MatchName("VESSEL", kNames);
  EXPECT_EQ(m.kind, Kind::kAmbiguous);
  EXPECT_FALSE(m.matched());
  EXPECT_EQ(m.candidates, (std::vector<std::size_t>{1, 2}));
  EXPECT_EQ(AmbiguousNameMessage("VESSEL", kNames, m),
            "'VESSEL' matches 2 names when letter case is ignored and none exactly: 'Vessel', 'vessel'; write one of "
            "them as it is");
}

TEST(NameMatchTest, OnlyAsciiLettersFoldAndNothingElseIsLoosened) {
  // Ö (UTF-8 C3 96) and ö (C3 B6) differ: only 'A'–'Z' fold.
  EXPECT_EQ(MatchName("ödem", kNames).kind, Kind::kNone);
  EXPECT_EQ(MatchName("Ödem", kNames).kind, Kind::kExact);
  // No trimming, no separators made equal, no prefixes.
  for (const char* name : {"facial nerve", " facial_nerve", "facial_nerve ", "facial", "brainstem2", ""}) {
    EXPECT_EQ(MatchName(name, kNames).kind, Kind::kNone) << "'" << name << "'";
  }
  // '@' (0x40) and '[' (0x5B) border 'A' and 'Z'; their lower-case neighbours '`' and '{' stay apart.
  EXPECT_FALSE(EqualIgnoringAsciiCase("@[", "`{"));
  EXPECT_TRUE(EqualIgnoringAsciiCase("AZaz09_", "azAZ09_"));
  EXPECT_FALSE(EqualIgnoringAsciiCase("abc", "abcd"));
}

TEST(NameMatchTest, ANameListedTwiceIsOneCandidate) {
  const std::vector<std::string> names = {"Vessel", "Vessel", "nerve"};
  const NameMatch m = MatchName("VESSEL", names);
  EXPECT_EQ(m.kind, Kind::kIgnoringCase);
  EXPECT_EQ(m.index, 0u);
}

TEST(NameMatchTest, NoNamesMatchNothing) {
  EXPECT_EQ(MatchName("vessel", std::vector<std::string>{}).kind, Kind::kNone);
}

}  // namespace
}  // namespace hapnav::sim
