#pragma once
// The untouchable region U as a set of per-object fields, each marked or not (docs/design.md §4, §5;
// paper §2: one click on a region marks its object untouchable, a second click releases it).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "haptics/distance_field.h"

namespace hapnav::haptics {

/// Signed distance to the union of the *marked* objects.
///
/// Evaluate(p_W) = the sample of the marked object with the least φ (its normal and in_bounds);
/// ties go to the lowest object index, so the result depends only on the set of marked objects,
/// never on the order they were marked in. With nothing marked, U is empty: φ = +∞ (the
/// distance to the empty set), normal zero, in_bounds true; force models see no contact.
/// A marked object's NaN φ (a non-finite query point) is returned as it is, never hidden.
///
/// Mark / Release / Toggle are O(1) and allocation free: a dense array of the marked object
/// indices plus each object's slot in it (swap-remove on release), reserved by AddObject.
/// Evaluate is O(marked count), noexcept and allocation free.
///
/// Threads: unlike the immutable fields, this one changes. Evaluate may run on several threads
/// at once, but AddObject / Mark / Release / Toggle must not run concurrently with anything
/// else on the same instance; the caller serialises them (e.g. between two haptic ticks).
class UntouchableField final : public DistanceField {
 public:
  UntouchableField() = default;

  /// Adds an (unmarked) object and returns its 0-based index. Not for the hot path: it may
  /// allocate. Throws std::invalid_argument for a null field.
  int AddObject(std::shared_ptr<const DistanceField> field, std::string name);

  /// Mark / release object `index`; marking a marked object or releasing an unmarked one does
  /// nothing. Toggle flips it and returns whether it is marked now.
  /// All throw std::out_of_range (naming the index and the object count) for a bad index.
  void Mark(int index);
  void Release(int index);
  bool Toggle(int index);
  bool IsMarked(int index) const;

  int marked_count() const { return marked_count_; }
  int object_count() const { return static_cast<int>(fields_.size()); }
  /// The name given to AddObject. Throws std::out_of_range for a bad index.
  const std::string& name(int index) const;
  /// The field of object `index`. Throws std::out_of_range for a bad index.
  const DistanceField& field(int index) const;

  FieldSample Evaluate(const Vec3& p_W) const noexcept override;
  /// Evaluate(p_W).phi_m from the marked objects' Phi (same choice, same bits).
  double Phi(const Vec3& p_W) const noexcept override;
  /// Evaluate / Phi of each point, bit for bit: each marked object's EvaluateMany / PhiMany over
  /// the points (in chunks of kChunk on the stack), combined by the same rule.
  void EvaluateMany(const Vec3* p_W, int n, FieldSample* out) const noexcept override;
  void PhiMany(const Vec3* p_W, int n, double* phi_m) const noexcept override;
  static constexpr int kChunk = 16;
  /// The largest bound of any object added (marked or not), so marking never loosens it.
  double lipschitz_bound() const noexcept override { return lipschitz_; }
  /// The largest tolerance of any object added (marked or not).
  double level_tolerance_m() const noexcept override { return level_tolerance_m_; }
  /// The marked objects' fields, in marking order (U is their union; none when nothing is marked).
  int part_count() const noexcept override { return marked_count_; }
  const DistanceField& part(int k) const noexcept override { return *fields_[marked_[k]]; }
  /// A shape number of its own, new at every AddObject / Mark / Release that changes the marks,
  /// seen through the marked objects' common frame: while every marked object keeps the shape it
  /// had when added and all sit at the same X_WO, U is that union of fixed shapes moved by X_WO.
  /// Otherwise (an object without a shape, or objects moving apart) none. Nothing marked: the
  /// empty region, fixed in the world. O(marked count), allocation free.
  FieldState state() const noexcept override;
  /// The least floor of the marked objects (+∞ with none marked).
  double lower_bound_floor_m() const noexcept override;

 private:
  void CheckIndex(const char* function, int index) const;

  double lipschitz_ = 1.0;
  double level_tolerance_m_ = 0.0;
  std::vector<std::shared_ptr<const DistanceField>> fields_;
  std::vector<std::string> names_;
  std::vector<int> slot_of_;  // position in marked_, −1 when unmarked
  std::vector<int> marked_;   // marked_[0 .. marked_count_) are the marked indices; size = object count
  int marked_count_ = 0;
  std::vector<std::uint64_t> added_shape_;  // each object's FieldState::shape when added
  ShapeNumber revision_;                    // renewed whenever the marks change
};

}  // namespace hapnav::haptics
