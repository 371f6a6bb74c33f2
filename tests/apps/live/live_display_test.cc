#include "apps/live/live_display.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace hapnav::apps {
namespace {

std::vector<haptics::ForceResult> Forces(double a_N, double b_N) {
  std::vector<haptics::ForceResult> r(2);
  r[0].force_W = haptics::Vec3(0, 0, a_N);
  r[1].force_W = haptics::Vec3(b_N, 0, 0);
  return r;
}

TEST(ForceHistory, KeepsTheLargestMagnitudeOfEachBinInARing) {
  ForceHistory h(2, 3, 2);  // 3 samples of 2 ticks each
  h.Add(0.001, Forces(1.0, 0.5));
  EXPECT_EQ(h.count(), 0);  // the bin is not full yet
  h.Add(0.002, Forces(-3.0, 0.25));
  ASSERT_EQ(h.count(), 1);
  EXPECT_EQ(h.values(0)[0], 3.0f);  // |F|, the bin's largest
  EXPECT_EQ(h.values(1)[0], 0.5f);
  EXPECT_DOUBLE_EQ(h.newest_t_s(), 0.002);
  for (int k = 3; k <= 8; ++k) h.Add(k * 1e-3, Forces(k, 0));
  // Bins (3, 4), (5, 6), (7, 8) fill the ring over the first; the oldest is at offset().
  ASSERT_EQ(h.count(), 3);
  const std::vector<float>& v = h.values(0);
  EXPECT_EQ(v[static_cast<std::size_t>(h.offset() % 3)], 4.0f);
  EXPECT_EQ(v[static_cast<std::size_t>((h.offset() + 2) % 3)], 8.0f);
  EXPECT_EQ(h.max_N(), 8.0f);
  EXPECT_DOUBLE_EQ(h.span_s(), 0.006);
}

TEST(ForceHistory, RefusesAnEmptyShape) {
  EXPECT_THROW(ForceHistory(0, 10, 1), std::invalid_argument);
  EXPECT_THROW(ForceHistory(1, 1, 1), std::invalid_argument);
  EXPECT_THROW(ForceHistory(1, 10, 0), std::invalid_argument);
}

TEST(ContactLog, OneEventWhenAContactBeginsAndOneWithItsDepthWhenItEnds) {
  ContactLog log(2);
  log.Add(0.1, {0.0, 0.0});
  EXPECT_TRUE(log.events().empty());
  log.Add(0.2, {1e-4, 0.0});
  log.Add(0.3, {3e-4, 0.0});
  log.Add(0.4, {2e-4, 0.0});
  EXPECT_TRUE(log.in_contact(0));
  log.Add(0.5, {0.0, 0.0});
  ASSERT_EQ(log.events().size(), 2u);
  EXPECT_TRUE(log.events()[0].begins);
  EXPECT_DOUBLE_EQ(log.events()[0].t_s, 0.2);
  EXPECT_FALSE(log.events()[1].begins);
  EXPECT_DOUBLE_EQ(log.events()[1].depth_m, 3e-4);  // the deepest of the contact
  EXPECT_FALSE(log.in_contact(0));
  EXPECT_FALSE(log.in_contact(1));
}

TEST(GreenToRed, RunsFromGreenToRedLinearlyAndClampsOutside) {
  const Rgb green = GreenToRed(0.0), red = GreenToRed(1.0), half = GreenToRed(0.5);
  EXPECT_GT(green.g, 0.8f);
  EXPECT_LT(green.r, 0.3f);
  EXPECT_GT(red.r, 0.9f);
  EXPECT_LT(red.g, 0.3f);
  // Linear: the middle is the mean of the ends (to float rounding).
  EXPECT_NEAR(half.r, 0.5f * (green.r + red.r), 1e-6f);
  EXPECT_NEAR(half.g, 0.5f * (green.g + red.g), 1e-6f);
  EXPECT_EQ(GreenToRed(-3.0).g, green.g);
  EXPECT_EQ(GreenToRed(7.0).r, red.r);
  EXPECT_EQ(GreenToRed(std::nan("")).r, red.r);  // a reading that is not a number shows as the worst
}

}  // namespace
}  // namespace hapnav::apps
