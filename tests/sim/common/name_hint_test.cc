// NameHint: the nearest valid names for a name that matches nothing, and the list of them.
#include "sim/common/name_hint.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace hapnav::sim {
namespace {

TEST(NameHint, EditDistanceIgnoresCaseAndCountsEachEdit) {
  EXPECT_EQ(CaselessEditDistance("vessel", "vessel"), 0);
  EXPECT_EQ(CaselessEditDistance("Vessel", "vESSEL"), 0);
  EXPECT_EQ(CaselessEditDistance("facial_nerv", "facial_nerve"), 1);  // one insertion
  EXPECT_EQ(CaselessEditDistance("tool_link", "tool_lnk"), 1);        // one deletion
  EXPECT_EQ(CaselessEditDistance("left lungs", "left lung"), 1);
  EXPECT_EQ(CaselessEditDistance("kitten", "sitting"), 3);  // the textbook case
  EXPECT_EQ(CaselessEditDistance("", "abc"), 3);
}

const std::vector<std::string> kTissues = {"brainstem",        "facial_nerve", "vestibulocochlear_nerve",
                                           "trigeminal_nerve", "vessel",       "tumour"};

TEST(NameHint, OnlyTheCaseDiffers) {
  EXPECT_EQ(NameHint("Facial_Nerve", kTissues).rfind("; names are case-sensitive: did you mean 'facial_nerve'?", 0), 0u)
      << NameHint("Facial_Nerve", kTissues);
}

TEST(NameHint, NearestNamesWithinAThirdOfTheLength) {
  EXPECT_EQ(NameHint("facial_nerv", kTissues).rfind("; did you mean 'facial_nerve'? (the 6 names: brainstem, ", 0), 0u)
      << NameHint("facial_nerv", kTissues);
  // Nothing near: no guess, only the list.
  EXPECT_EQ(NameHint("liver", kTissues),
            " (the 6 names: brainstem, facial_nerve, vestibulocochlear_nerve, trigeminal_nerve, vessel, tumour)");
  // Two at the same distance: both offered.
  EXPECT_NE(NameHint("link_2", {"link_1", "link_3", "base"}).find("did you mean 'link_1' or 'link_3'?"),
            std::string::npos);
}

TEST(NameHint, LongListsAreCut) {
  std::vector<std::string> links;
  for (int i = 0; i < 30001; ++i) links.push_back(std::string("l").append(std::to_string(i)));
  const std::string hint = NameHint("tool", links, 5);
  EXPECT_NE(hint.find("(the 30001 names: l0, l1, l2, l3, l4, and 29996 more)"), std::string::npos) << hint;
  EXPECT_EQ(NameHint("x", {}), " (there are none)");
}

}  // namespace
}  // namespace hapnav::sim
