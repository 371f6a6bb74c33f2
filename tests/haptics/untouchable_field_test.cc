#include "haptics/untouchable_field.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "haptics/analytic_fields.h"

namespace hapnav::haptics {
namespace {

// Spheres along x, plus two planes through the same point with different normals (a tie
// everywhere on that point), to see which normal wins.
struct Scene {
  UntouchableField field;
  std::vector<std::shared_ptr<const DistanceField>> members;
  Scene() {
    for (int i = 0; i < 6; ++i) members.push_back(std::make_shared<SphereField>(Vec3(0.02 * i, 0, 0), 0.005));
    members.push_back(std::make_shared<PlaneField>(Vec3(0, 0.05, 0), Vec3::UnitY()));
    members.push_back(std::make_shared<PlaneField>(Vec3(0, 0.05, 0), Vec3(0, 1, 1)));
    for (std::size_t i = 0; i < members.size(); ++i) field.AddObject(members[i], "object " + std::to_string(i));
  }
  // The reference: min over the marked set, ties to the lowest index.
  FieldSample Reference(const std::set<int>& marked, const Vec3& p) const {
    FieldSample best{std::numeric_limits<double>::infinity(), Vec3::Zero(), true};
    for (int i : marked) {
      const FieldSample s = members[i]->Evaluate(p);
      if (s.phi_m < best.phi_m) best = s;
    }
    return best;
  }
};

TEST(UntouchableField, EmptyRegionIsInfinitelyFar) {
  Scene scene;
  EXPECT_EQ(scene.field.object_count(), 8);
  EXPECT_EQ(scene.field.marked_count(), 0);
  const FieldSample s = scene.field.Evaluate(Vec3(0.01, 0, 0));
  EXPECT_EQ(s.phi_m, std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.normal_W, Vec3::Zero());
  EXPECT_TRUE(s.in_bounds);
  EXPECT_EQ(UntouchableField().Evaluate(Vec3::Zero()).phi_m, std::numeric_limits<double>::infinity());
}

TEST(UntouchableField, MarkReleaseToggleAndNames) {
  Scene scene;
  UntouchableField& f = scene.field;
  EXPECT_EQ(f.name(3), "object 3");
  f.Mark(2);
  f.Mark(2);  // idempotent
  EXPECT_EQ(f.marked_count(), 1);
  EXPECT_TRUE(f.IsMarked(2));
  const Vec3 p(0.041, 0.003, 0);
  EXPECT_EQ(f.Evaluate(p).phi_m, scene.members[2]->Evaluate(p).phi_m);
  f.Mark(3);
  EXPECT_EQ(f.Evaluate(Vec3(0.058, 0, 0)).phi_m, scene.members[3]->Evaluate(Vec3(0.058, 0, 0)).phi_m);
  f.Release(3);
  f.Release(3);  // idempotent
  EXPECT_EQ(f.marked_count(), 1);
  EXPECT_EQ(f.Evaluate(Vec3(0.058, 0, 0)).phi_m, scene.members[2]->Evaluate(Vec3(0.058, 0, 0)).phi_m);
  EXPECT_TRUE(f.Toggle(5));
  EXPECT_FALSE(f.Toggle(5));
  EXPECT_FALSE(f.Toggle(2));
  EXPECT_EQ(f.marked_count(), 0);
  EXPECT_FALSE(f.IsMarked(2));
}

TEST(UntouchableField, ResultDependsOnlyOnTheMarkedSet) {
  // Random mark/release/toggle sequences against a std::set model; the field must equal the
  // reference exactly (same arithmetic, same minimiser), whatever the order of marking.
  Scene scene;
  std::mt19937 rng(30);
  std::uniform_int_distribution<int> pick(0, 7), op(0, 2);
  std::uniform_real_distribution<double> coord(-0.02, 0.12);
  std::set<int> model;
  for (int n = 0; n < 3000; ++n) {
    const int i = pick(rng);
    switch (op(rng)) {
      case 0:
        scene.field.Mark(i);
        model.insert(i);
        break;
      case 1:
        scene.field.Release(i);
        model.erase(i);
        break;
      default: {
        const bool now = scene.field.Toggle(i);
        ASSERT_EQ(now, model.count(i) == 0);
        if (now) {
          model.insert(i);
        } else {
          model.erase(i);
        }
      }
    }
    ASSERT_EQ(scene.field.marked_count(), static_cast<int>(model.size()));
    for (int j = 0; j < 8; ++j) ASSERT_EQ(scene.field.IsMarked(j), model.count(j) == 1);
    const Vec3 p(coord(rng), coord(rng) * 0.5, coord(rng) * 0.2);
    const FieldSample got = scene.field.Evaluate(p), want = scene.Reference(model, p);
    ASSERT_EQ(got.phi_m, want.phi_m);
    ASSERT_EQ(got.normal_W, want.normal_W);
  }
}

TEST(UntouchableField, TiesGoToTheLowestObjectIndex) {
  // Objects 6 and 7 are planes through (0, 0.05, 0): φ = 0 for both there.
  const Vec3 on_both(0.3, 0.05, 0);
  for (const bool seven_first : {true, false}) {
    Scene scene;
    if (seven_first) {
      scene.field.Mark(7);
      scene.field.Mark(6);
    } else {
      scene.field.Mark(6);
      scene.field.Mark(7);
    }
    EXPECT_EQ(scene.field.Evaluate(on_both).normal_W, Vec3::UnitY()) << seven_first;
    scene.field.Release(6);
    EXPECT_LT((scene.field.Evaluate(on_both).normal_W - Vec3(0, 1, 1).normalized()).norm(), 1e-15);
  }
}

TEST(UntouchableField, NonFiniteQueryPropagatesNaN) {
  // A NaN from any marked object must reach the force path (which faults to zero force on
  // it) instead of being dropped by the min.
  Scene scene;
  scene.field.Mark(1);
  scene.field.Mark(4);
  EXPECT_TRUE(std::isnan(scene.field.Evaluate(Vec3(std::nan(""), 0, 0)).phi_m));
  const UnionField u(scene.members);
  EXPECT_TRUE(std::isnan(u.Evaluate(Vec3(0, std::nan(""), 0)).phi_m));
}

TEST(UntouchableField, BatchedReadingsAreEvaluateBitForBit) {
  // EvaluateMany / PhiMany combine the marked objects' batches by Evaluate's rule: nothing, one
  // and several objects marked, ties on the shared plane, NaN queries, more points than a chunk.
  std::vector<Vec3> points;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-0.2, 0.4);
  for (int n = 0; n < 3 * UntouchableField::kChunk + 5; ++n) points.emplace_back(u(rng), u(rng), u(rng));
  points[3] = Vec3(0.3, 0.05, 0);  // on both planes 6 and 7
  points[20] = Vec3(std::nan(""), 0, 0);
  for (const std::vector<int>& marks : std::vector<std::vector<int>>{{}, {4}, {7, 6}, {1, 4, 6, 7}}) {
    Scene scene;
    for (int m : marks) scene.field.Mark(m);
    std::vector<FieldSample> many(points.size());
    std::vector<double> phis(points.size());
    scene.field.EvaluateMany(points.data(), static_cast<int>(points.size()), many.data());
    scene.field.PhiMany(points.data(), static_cast<int>(points.size()), phis.data());
    for (std::size_t m = 0; m < points.size(); ++m) {
      const FieldSample one = scene.field.Evaluate(points[m]);
      if (std::isnan(one.phi_m)) {
        ASSERT_TRUE(std::isnan(many[m].phi_m) && std::isnan(phis[m]));
        continue;
      }
      ASSERT_EQ(one.phi_m, many[m].phi_m);
      ASSERT_EQ(one.phi_m, phis[m]);
      ASSERT_EQ(one.normal_W, many[m].normal_W);
      ASSERT_EQ(one.in_bounds, many[m].in_bounds);
    }
  }
}

TEST(UntouchableField, BadIndicesThrowOutOfRangeNamingIndexAndCount) {
  Scene scene;
  auto message = [&](auto&& f) {
    try {
      f();
    } catch (const std::out_of_range& e) {
      return std::string(e.what());
    }
    return std::string("<no throw>");
  };
  for (int bad : {-1, 8, 1000}) {
    const std::string m = message([&] { scene.field.Mark(bad); });
    EXPECT_NE(m.find("index " + std::to_string(bad)), std::string::npos) << m;
    EXPECT_NE(m.find("object count 8"), std::string::npos) << m;
    EXPECT_THROW(scene.field.Release(bad), std::out_of_range);
    EXPECT_THROW(scene.field.Toggle(bad), std::out_of_range);
    EXPECT_THROW((void)scene.field.IsMarked(bad), std::out_of_range);
    EXPECT_THROW((void)scene.field.name(bad), std::out_of_range);
  }
  EXPECT_THROW(scene.field.AddObject(nullptr, "nothing"), std::invalid_argument);
  EXPECT_EQ(scene.field.object_count(), 8);
}

TEST(UntouchableField, MarkingAllAtOnceFitsTheReservedSlots) {
  Scene scene;
  for (int i = 7; i >= 0; --i) scene.field.Mark(i);
  EXPECT_EQ(scene.field.marked_count(), 8);
  for (int i = 0; i < 8; i += 2) scene.field.Release(i);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(scene.field.IsMarked(i), i % 2 == 1);
  EXPECT_EQ(scene.field.AddObject(std::make_shared<SphereField>(Vec3::Zero(), 1.0), "late"), 8);
  EXPECT_FALSE(scene.field.IsMarked(8));
  scene.field.Mark(8);
  EXPECT_EQ(scene.field.marked_count(), 5);
  EXPECT_EQ(scene.field.name(8), "late");
}

}  // namespace
}  // namespace hapnav::haptics
