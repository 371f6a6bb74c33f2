#include "haptics/mapping_function.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace hapnav::haptics {
namespace {

TEST(MappingFunction, DefaultIsThePapersLinearMapping) {
  const MappingFunction g;
  // The paper: y = 0.35·x with x in mm and y in N, so 1 mm gives 0.35 N (floating-point exact
  // up to one rounding of 350·1e-3).
  EXPECT_NEAR(g(1e-3), 0.35, 1e-15);
  EXPECT_NEAR(g(2.5e-3), 0.875, 1e-15);
  EXPECT_EQ(g(0.0), 0.0);
  EXPECT_EQ(g(-1e-3), 0.0);
  EXPECT_EQ(g(NAN), 0.0);
  EXPECT_EQ(g.initial_stiffness_N_per_m(), 350.0);
}

TEST(MappingFunction, SaturatingLinear) {
  const MappingFunction g = MappingFunction::SaturatingLinear(1000.0, 0.5);
  EXPECT_DOUBLE_EQ(g(0.2e-3), 0.2);
  EXPECT_DOUBLE_EQ(g(1e-3), 0.5);
  EXPECT_DOUBLE_EQ(g(1.0), 0.5);
}

TEST(MappingFunction, TableInterpolatesAndExtrapolates) {
  const MappingFunction g = MappingFunction::Table({{1e-3, 0.1}, {2e-3, 0.5}});
  EXPECT_DOUBLE_EQ(g(0.5e-3), 0.05);  // through the implied (0, 0)
  EXPECT_DOUBLE_EQ(g(1.5e-3), 0.3);   // between the points
  EXPECT_NEAR(g(3e-3), 0.9, 1e-12);   // beyond: the last slope, 400 N/m
  EXPECT_DOUBLE_EQ(g.initial_stiffness_N_per_m(), 100.0);
}

TEST(MappingFunction, WithStiffnessKeepsTheKindAndItsShape) {
  const MappingFunction linear = MappingFunction::Linear(350.0).WithStiffness(700.0);
  EXPECT_EQ(linear.kind(), MappingFunction::Kind::kLinear);
  EXPECT_DOUBLE_EQ(linear(1e-3), 0.7);
  const MappingFunction saturating = MappingFunction::SaturatingLinear(350.0, 1.0).WithStiffness(100.0);
  EXPECT_EQ(saturating.kind(), MappingFunction::Kind::kSaturatingLinear);
  EXPECT_DOUBLE_EQ(saturating(1e-3), 0.1);
  EXPECT_DOUBLE_EQ(saturating(1.0), 1.0);  // the same saturation
  // A table of initial slope 100 N/m scaled to 300 N/m: every force × 3.
  const MappingFunction table = MappingFunction::Table({{1e-3, 0.1}, {2e-3, 0.5}}).WithStiffness(300.0);
  EXPECT_EQ(table.kind(), MappingFunction::Kind::kTable);
  EXPECT_NEAR(table.initial_stiffness_N_per_m(), 300.0, 1e-9);
  EXPECT_NEAR(table(1.5e-3), 3 * 0.3, 1e-12);
  EXPECT_NEAR(table(3e-3), 3 * 0.9, 1e-12);
  EXPECT_THROW(linear.WithStiffness(0.0), std::invalid_argument);
  EXPECT_THROW(linear.WithStiffness(std::nan("")), std::invalid_argument);
}

TEST(MappingFunction, RejectsBadParameters) {
  EXPECT_THROW(MappingFunction::Linear(0.0), std::invalid_argument);
  EXPECT_THROW(MappingFunction::Linear(NAN), std::invalid_argument);
  EXPECT_THROW(MappingFunction::SaturatingLinear(100.0, -1.0), std::invalid_argument);
  EXPECT_THROW(MappingFunction::Table({}), std::invalid_argument);
  EXPECT_THROW(MappingFunction::Table({{0.0, 0.1}, {1e-3, 0.2}}), std::invalid_argument);   // jump at contact
  EXPECT_THROW(MappingFunction::Table({{2e-3, 0.1}, {1e-3, 0.2}}), std::invalid_argument);  // x not increasing
  EXPECT_THROW(MappingFunction::Table({{1e-3, 0.3}, {2e-3, 0.2}}), std::invalid_argument);  // decreasing force
  EXPECT_THROW(MappingFunction::Table({{0.0, 0.0}}), std::invalid_argument);                // no slope
}

}  // namespace
}  // namespace hapnav::haptics
