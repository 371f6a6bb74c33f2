// Carried bounds (haptics/carried_bounds.h), in ToolSurfaceDistance and in the satellite models'
// culling: a tool walking in small steps, with jumps, tilts, moving tissue and marks changing under
// it, reads exactly what a reader without memory reads, bit for bit, while reading far fewer points.

#include "haptics/carried_bounds.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "haptics/analytic_fields.h"
#include "haptics/force_model.h"
#include "haptics/moving_field.h"
#include "haptics/region_library.h"
#include "haptics/tool_surface_distance.h"
#include "haptics/untouchable_field.h"

namespace hapnav::haptics {
namespace {

constexpr double mm = 1e-3;

// Forwards every reading to `inner` and counts the points read. With `opaque` it reports no
// shape (FieldState{}), so a tool distance reading it keeps nothing from call to call: the
// reference pass every time.
class ReadingCounter final : public DistanceField {
 public:
  ReadingCounter(std::shared_ptr<const DistanceField> inner, bool opaque) : inner_(std::move(inner)), opaque_(opaque) {}
  FieldSample Evaluate(const Vec3& p_W) const noexcept override {
    ++reads_;
    return inner_->Evaluate(p_W);
  }
  double Phi(const Vec3& p_W) const noexcept override {
    ++reads_;
    return inner_->Phi(p_W);
  }
  void EvaluateMany(const Vec3* p_W, int n, FieldSample* out) const noexcept override {
    reads_ += n;
    inner_->EvaluateMany(p_W, n, out);
  }
  void PhiMany(const Vec3* p_W, int n, double* phi_m) const noexcept override {
    reads_ += n;
    inner_->PhiMany(p_W, n, phi_m);
  }
  double lipschitz_bound() const noexcept override { return inner_->lipschitz_bound(); }
  double level_tolerance_m() const noexcept override { return inner_->level_tolerance_m(); }
  FieldState state() const noexcept override { return opaque_ ? FieldState{} : inner_->state(); }
  double lower_bound_floor_m() const noexcept override { return inner_->lower_bound_floor_m(); }
  long reads() const { return reads_; }

 private:
  std::shared_ptr<const DistanceField> inner_;
  bool opaque_;
  mutable long reads_ = 0;
};

ToolShape Cylinder() {
  ToolShape t;
  t.kind = ToolShapeKind::kCylinder;
  t.radius_m = 1 * mm;
  t.length_m = 45 * mm;
  return t;
}

// The same objects twice: once as they are (their memory carried) and once opaque (none), each
// object read through its own counter; marks are applied to both.
struct TwinFields {
  UntouchableField carried, reference;
  std::vector<std::shared_ptr<ReadingCounter>> carried_parts, reference_parts;
  std::vector<std::shared_ptr<MovingField>> movers;  // the objects that move, shared by both
  void Add(std::shared_ptr<const DistanceField> object) {
    carried_parts.push_back(std::make_shared<ReadingCounter>(object, false));
    reference_parts.push_back(std::make_shared<ReadingCounter>(object, true));
    carried.Mark(carried.AddObject(carried_parts.back(), "object"));
    reference.Mark(reference.AddObject(reference_parts.back(), "object"));
  }
  void SetMarked(int index, bool marked) {
    if (marked) {
      carried.Mark(index);
      reference.Mark(index);
    } else {
      carried.Release(index);
      reference.Release(index);
    }
  }
  long Reads(const std::vector<std::shared_ptr<ReadingCounter>>& parts) const {
    long n = 0;
    for (const auto& p : parts) n += p->reads();
    return n;
  }
};

// Every query of a tool distance with memory (its minimum, the nearest point and window per object,
// the depth) equals the same query of one without, bit for bit,
// on a walk over `fields`: steps of 1–8 µm (a tool at 1–8 mm/s in a 1 kHz tick) with a slow tilt,
// a jump of 1.5 mm every 700 steps, the movers pulsing (0.3 mm, 0.02 rad), and object 1 released
// over steps [900, 1400).
void Walk(TwinFields& fields, double below_m) {
  const ToolShape tool = Cylinder();
  const ToolSurfaceDistance carried(tool), reference(tool);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vec3 tip(0.3 * mm, 0.2 * mm, 4 * mm);
  std::vector<ToolSurfaceDistance::PartNearest> near_a(8), near_b(8);
  std::vector<ToolSurfaceDistance::PointReading> below_a(2200), below_b(2200);
  int carried_minima = 0;
  for (int step = 0; step < 2400; ++step) {
    SCOPED_TRACE("step " + std::to_string(step));
    const double t = 1e-3 * step;
    // Down to 0.6 mm into the objects by step 1200, then back up; wobbling sideways.
    const double speed = (1 + 7 * (0.5 + 0.5 * std::sin(3.1 * t))) * 1e-6;
    tip += Vec3(0.3 * speed * u(rng), 0.3 * speed * u(rng), step < 1200 ? -speed : speed);
    if (step % 700 == 699) tip += 1.5 * mm * Vec3(u(rng), u(rng), 0.3 * u(rng)).normalized();
    Pose X_WT = Pose::Identity();
    X_WT.linear() = (Eigen::AngleAxisd(0.4 * std::sin(0.7 * t), Vec3::UnitX()) *
                     Eigen::AngleAxisd(0.2 * std::cos(1.3 * t), Vec3::UnitY()))
                        .toRotationMatrix();
    X_WT.translation() = tip;
    for (const auto& mover : fields.movers) {
      Pose X_WO = Pose::Identity();
      X_WO.linear() = Eigen::AngleAxisd(0.02 * std::sin(6.0 * t), Vec3::UnitY()).toRotationMatrix();
      X_WO.translation() = Vec3(0, 0.3 * mm * std::sin(6.0 * t), 0.1 * mm * std::cos(6.0 * t));
      mover->set_X_WO(X_WO);
    }
    if (fields.carried_parts.size() > 1 && (step == 900 || step == 1400)) fields.SetMarked(1, step == 1400);

    const double a = carried(X_WT, fields.carried), b = reference(X_WT, fields.reference);
    ASSERT_EQ(a, b);
    // The contact monitor's depth, of the union and of each object.
    ASSERT_EQ(carried.Depth(X_WT, fields.carried), reference.Depth(X_WT, fields.reference));
    for (std::size_t k = 0; k < fields.carried_parts.size(); ++k)
      ASSERT_EQ(carried.Depth(X_WT, *fields.carried_parts[k]), reference.Depth(X_WT, *fields.reference_parts[k]));
    int dropped_a = 0, dropped_b = 0;
    const std::size_t na = carried.NearestPerPart(X_WT, fields.carried, below_m, near_a, &dropped_a);
    const std::size_t nb = reference.NearestPerPart(X_WT, fields.reference, below_m, near_b, &dropped_b);
    ASSERT_EQ(na, nb);
    ASSERT_EQ(dropped_a, dropped_b);
    for (std::size_t j = 0; j < na; ++j) {
      ASSERT_EQ(near_a[j].part, near_b[j].part);
      ASSERT_EQ(near_a[j].phi_m, near_b[j].phi_m);
      ASSERT_EQ(near_a[j].p_T, near_b[j].p_T);
      ASSERT_EQ(near_a[j].n_T, near_b[j].n_T);
      // continuous_aura's window: every point within 0.3 mm of the part's minimum, in order.
      const double window = near_a[j].phi_m + 0.3 * mm;
      const std::size_t ma = carried.PointsBelow(X_WT, fields.carried.part(near_a[j].part), window, below_a);
      const std::size_t mb = reference.PointsBelow(X_WT, fields.reference.part(near_b[j].part), window, below_b);
      ASSERT_EQ(ma, mb);
      for (std::size_t i = 0; i < ma; ++i) {
        ASSERT_EQ(below_a[i].phi_m, below_b[i].phi_m);
        ASSERT_EQ(below_a[i].p_T, below_b[i].p_T);
      }
    }
    if (a < 3 * mm) ++carried_minima;
  }
  EXPECT_GT(carried_minima, 1000);  // most of the walk is within the fields' padding
}

// The voxel gap (two 1 mm nerves, 0.25 mm voxels, one smoothing pass), both nerves pulsing.
TEST(CarriedBounds, AToolWalkingOverPulsingVoxelNervesReadsWhatAToolWithoutMemoryReads) {
  RegionConfig o;
  o.shape = RegionShape::kGap;
  o.voxel_size_m = 0.25 * mm;
  o.smoothing_passes = 1;
  const Region gap = MakeRegion(o);
  ASSERT_EQ(gap.field->part_count(), 2);
  TwinFields fields;
  for (int k = 0; k < 2; ++k) {
    // The region's objects outlive the walk (gap holds them).
    auto mover = std::make_shared<MovingField>(std::shared_ptr<const DistanceField>(gap.field, &gap.field->part(k)));
    fields.movers.push_back(mover);
    fields.Add(mover);
  }
  Walk(fields, 2 * mm);
  const long carried_reads = fields.Reads(fields.carried_parts), reference_reads = fields.Reads(fields.reference_parts);
  // The memory must pay: a step moves the sample ≲ 10 µm, so a point is re-read only once the
  // minimum comes within L·(its carried motion) of it; the reference pass reads whole clusters
  // near the nerves every call. A quarter is a loose bound on that.
  EXPECT_LT(carried_reads * 4, reference_reads) << carried_reads << " vs " << reference_reads;
}

// Exact fields (no floor: every minimum is carried) and a fixed voxel sphere together, unmoved.
TEST(CarriedBounds, AToolWalkingOverExactAndVoxelObjectsReadsWhatAToolWithoutMemoryReads) {
  RegionConfig o;
  o.shape = RegionShape::kSphere;
  o.voxel_size_m = 0.5 * mm;
  const Region sphere = MakeRegion(o);
  TwinFields fields;
  fields.Add(
      std::make_shared<CapsuleField>(Vec3(-10 * mm, 2.5 * mm, -1 * mm), Vec3(10 * mm, 2.5 * mm, -1 * mm), 1 * mm));
  fields.Add(std::shared_ptr<const DistanceField>(sphere.field, &sphere.field->part(0)));
  fields.Add(std::make_shared<SphereField>(Vec3(0, -3 * mm, 1 * mm), 0.8 * mm));
  Walk(fields, 2 * mm);
  const long carried_reads = fields.Reads(fields.carried_parts), reference_reads = fields.Reads(fields.reference_parts);
  // Smaller objects than the nerves above: the depth's tree already rules out more of the sample
  // by its references, so the memory saves less there; a third is still a loose bound.
  EXPECT_LT(carried_reads * 3, reference_reads) << carried_reads << " vs " << reference_reads;
}

// A flat-ended tool standing square on a plane: every point of its bottom disc reads the same φ,
// so NearestPerPart's point is decided by the reading order; the carried pass sees the tie and
// leaves it to the reference pass, which gives the same point as a tool without memory.
TEST(CarriedBounds, ATieAtTheMinimumIsDecidedAsWithoutMemory) {
  TwinFields fields;
  fields.Add(std::make_shared<PlaneField>(Vec3::Zero(), Vec3::UnitZ()));
  const ToolSurfaceDistance carried(Cylinder()), reference(Cylinder());
  std::vector<ToolSurfaceDistance::PartNearest> a(1), b(1);
  for (int step = 0; step < 200; ++step) {
    Pose X_WT = Pose::Identity();
    X_WT.translation() = Vec3(0, 0, 1 * mm - 4e-6 * step);
    ASSERT_EQ(carried.NearestPerPart(X_WT, fields.carried, 2 * mm, a),
              reference.NearestPerPart(X_WT, fields.reference, 2 * mm, b));
    ASSERT_EQ(a[0].p_T, b[0].p_T) << step;
    ASSERT_EQ(a[0].phi_m, b[0].phi_m) << step;
    ASSERT_EQ(carried(X_WT, fields.carried), reference(X_WT, fields.reference)) << step;
  }
}

// Shape numbers follow the content: a copy has its original's, a moved-from field a new one, a
// moving field its inner field's through its pose, a field that may change in any way none.
TEST(CarriedBounds, ShapeNumbersFollowTheFieldsContent) {
  const SphereField a(Vec3::Zero(), 1 * mm);
  const SphereField copy = a;
  EXPECT_NE(a.state().shape, 0u);
  EXPECT_EQ(copy.state().shape, a.state().shape);
  EXPECT_NE(SphereField(Vec3::Zero(), 1 * mm).state().shape, a.state().shape);
  SphereField source(Vec3::Zero(), 2 * mm);
  const std::uint64_t before = source.state().shape;
  const SphereField moved = std::move(source);
  EXPECT_EQ(moved.state().shape, before);
  EXPECT_NE(source.state().shape, before);  // NOLINT(bugprone-use-after-move): that is the point

  auto inner = std::make_shared<SphereField>(Vec3::Zero(), 1 * mm);
  MovingField mover(inner);
  Pose X_WO = Pose::Identity();
  X_WO.translation() = Vec3(1 * mm, 0, 0);
  mover.set_X_WO(X_WO);
  EXPECT_EQ(mover.state().shape, inner->state().shape);
  EXPECT_TRUE(mover.state().X_WO.isApprox(X_WO, 0.0));
  const MovingField of_opaque(std::make_shared<ReadingCounter>(inner, true));
  EXPECT_EQ(of_opaque.state().shape, 0u);
  // A union of marked objects: the empty region is a shape of its own; a mark makes a new one,
  // seen through the objects' frame; an object without a shape leaves it none.
  UntouchableField marks;
  const std::uint64_t empty = marks.state().shape;
  EXPECT_NE(empty, 0u);
  marks.Mark(marks.AddObject(std::make_shared<MovingField>(mover), "moving"));
  EXPECT_NE(marks.state().shape, 0u);
  EXPECT_NE(marks.state().shape, empty);
  EXPECT_TRUE(marks.state().X_WO.isApprox(X_WO, 0.0));
  marks.Mark(marks.AddObject(std::make_shared<ReadingCounter>(inner, true), "opaque"));
  EXPECT_EQ(marks.state().shape, 0u);

  ShapeNumber n;
  const std::uint64_t first = n.value();
  n.Renew();
  EXPECT_NE(n.value(), first);
}

// A part the memory has no room for takes the least recently used slot, fresh: a tool reading
// more objects than slots, in turn, still reads what a tool without memory reads.
TEST(CarriedBounds, MoreObjectsThanSlotsStillReadTheSame) {
  TwinFields fields;
  for (int k = 0; k < CarriedBounds::kSlots + 3; ++k)
    fields.Add(std::make_shared<SphereField>(Vec3(3 * mm * k, 0, -1 * mm), 1 * mm));
  const ToolSurfaceDistance carried(Cylinder()), reference(Cylinder());
  std::vector<ToolSurfaceDistance::PartNearest> a(16), b(16);
  for (int step = 0; step < 300; ++step) {
    Pose X_WT = Pose::Identity();
    X_WT.translation() = Vec3(0.11 * mm * step, 0.5 * mm, 0.5 * mm);
    ASSERT_EQ(carried(X_WT, fields.carried), reference(X_WT, fields.reference)) << step;
    const std::size_t n = carried.NearestPerPart(X_WT, fields.carried, 2 * mm, a);
    ASSERT_EQ(n, reference.NearestPerPart(X_WT, fields.reference, 2 * mm, b)) << step;
    for (std::size_t j = 0; j < n; ++j) {
      ASSERT_EQ(a[j].phi_m, b[j].phi_m) << step;
      ASSERT_EQ(a[j].p_T, b[j].p_T) << step;
    }
  }
}

// The satellite models: a model reading a field that carries nothing (opaque) and one reading the
// same field as it is give the same update, bit for bit, on a walk into and along voxel regions —
// every output a run writes (force, torque, contacts, opposed, crossed) and each satellite's
// penetration and force — with the objects pulsing together (the union keeps one frame, so its
// bounds are carried) or apart (it reports no shape: nothing is carried), and a mark released and
// set again. A satellite the carried bounds leave out reads φ ≥ m + L·δ, which gives no force and
// no stalk in the model without memory either.
TEST(CarriedBounds, SatelliteModelsWalkingOverVoxelRegionsGiveTheUpdateOfModelsWithoutMemory) {
  struct Case {
    RegionShape shape;
    double voxel_m;
    bool apart;  // the objects pulse out of step
  };
  for (const Case& c : {Case{RegionShape::kGap, 0.25 * mm, false}, Case{RegionShape::kCorner, 0.5 * mm, false},
                        Case{RegionShape::kGap, 0.5 * mm, true}, Case{RegionShape::kOblique, 0.25 * mm, false}}) {
    RegionConfig o;
    o.shape = c.shape;
    o.voxel_size_m = c.voxel_m;
    o.smoothing_passes = 1;
    // Room for the aura models' silent level m + L·δ (L ≤ √3 + the quantisation's share) below the
    // padding, where bounds are carried (ForceModel::CarriedFor).
    o.padding_m = 4 * mm;
    const Region region = MakeRegion(o);
    // The region's objects, each carried by a moving frame, in a union of their own.
    auto field = std::make_shared<UntouchableField>();
    std::vector<std::shared_ptr<MovingField>> movers;
    for (int k = 0; k < region.field->part_count(); ++k) {
      movers.push_back(
          std::make_shared<MovingField>(std::shared_ptr<const DistanceField>(region.field, &region.field->part(k))));
      field->Mark(field->AddObject(movers.back(), "object"));
    }
    const ReadingCounter carried_field(field, false), reference_field(field, true);
    for (const ForceModelKind kind : {ForceModelKind::kMaxNormal, ForceModelKind::kSum, ForceModelKind::kSurfaceSum}) {
      for (const LayoutKind layout : {LayoutKind::kCube26, LayoutKind::kFibonacci}) {
        if (kind == ForceModelKind::kSurfaceSum && layout == LayoutKind::kFibonacci) continue;  // the shell has none
        SCOPED_TRACE(std::string(ToString(c.shape)) + " " + std::to_string(c.voxel_m / mm) + " mm" +
                     (c.apart ? " apart " : " ") + std::string(ToString(kind)) + " " + std::string(ToString(layout)));
        HapticsConfig config;
        config.tool = Cylinder();
        config.layout.kind = layout;
        config.layout.count = layout == LayoutKind::kFibonacci ? 128 : 26;
        config.pointshell_spacing_m = c.voxel_m;
        ForceModel with_memory = MakeForceModel(kind, config), without = MakeForceModel(kind, config);
        const long reads_before = carried_field.reads(), reference_before = reference_field.reads();
        std::mt19937 rng(3);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        // Off the gap's centre line, so that the tool's side meets a nerve.
        Vec3 tip(0.2 * mm, 1.2 * mm, 4.5 * mm);
        int in_contact = 0;
        for (int step = 0; step < 1500; ++step) {
          const double t = 1e-3 * step;
          // Down at 3–7 µm a tick from 4.5 mm above to 0.5 mm into the region (the satellites
          // crossing m + L·δ on the way), then sliding along x.
          const double speed = (5 + 2 * std::sin(5.0 * t)) * 1e-6;
          tip += step < 1000 ? Vec3(0.2 * speed * u(rng), 0.2 * speed * u(rng), -speed)
                             : Vec3(speed, 0.2 * speed * u(rng), 0.1 * speed * u(rng));
          tip.z() = std::max(tip.z(), -0.5 * mm);
          Pose X_WT = Pose::Identity();
          X_WT.linear() = Eigen::AngleAxisd(0.3 * std::sin(0.9 * t), Vec3::UnitX()).toRotationMatrix();
          X_WT.translation() = tip;
          for (std::size_t k = 0; k < movers.size(); ++k) {
            const double phase = c.apart ? 1.3 * static_cast<double>(k) : 0.0;
            Pose X_WO = Pose::Identity();
            X_WO.translation() = Vec3(0, 0.05 * mm * std::sin(6.0 * t + phase), 0.05 * mm * std::cos(6.0 * t + phase));
            movers[k]->set_X_WO(X_WO);
          }
          if (step == 500 || step == 650) field->Toggle(0);
          const ForceResult a = with_memory.Evaluate(X_WT, carried_field);
          const ForceResult b = without.Evaluate(X_WT, reference_field);
          ASSERT_EQ(a.force_W, b.force_W) << "step " << step;
          ASSERT_EQ(a.torque_W, b.torque_W) << "step " << step;
          ASSERT_EQ(a.sum_force_W, b.sum_force_W) << "step " << step;
          ASSERT_EQ(a.contacts, b.contacts) << "step " << step;
          ASSERT_EQ(a.crossed, b.crossed) << "step " << step;
          ASSERT_EQ(a.opposed, b.opposed) << "step " << step;
          ASSERT_EQ(a.fault, b.fault) << "step " << step;
          const std::span<const SatelliteState> sa = with_memory.satellite_states(), sb = without.satellite_states();
          for (std::size_t i = 0; i < sa.size(); ++i) {
            ASSERT_EQ(sa[i].penetration_m, sb[i].penetration_m) << "step " << step << " satellite " << i;
            ASSERT_EQ(sa[i].force_W, sb[i].force_W) << "step " << step << " satellite " << i;
          }
          if (a.contacts > 0) ++in_contact;
        }
        EXPECT_GT(in_contact, 300);  // the walk reaches the region and stays in it
        const long carried_reads = carried_field.reads() - reads_before;
        const long reference_reads = reference_field.reads() - reference_before;
        // Never more readings. The point shell (no aura: a point is silent once its bound is
        // above 0) leaves out most of what the references read when the union has one frame;
        // out of step it has none, but for the ticks with one object marked. An aura model's
        // satellites stand δ out, within m + L·δ of these small regions for most of the walk.
        EXPECT_LE(carried_reads, reference_reads);
        if (kind == ForceModelKind::kSurfaceSum && !c.apart) {
          EXPECT_LT(carried_reads * 2, reference_reads) << carried_reads << " vs " << reference_reads;
        }
      }
    }
  }
}

}  // namespace
}  // namespace hapnav::haptics
