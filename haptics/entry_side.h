#pragma once
// The side a satellite's root entered a region from: the thin-structure rule past a structure's
// middle (ForceModel, docs/force-models.md "Thin structures").
//
// A distance field knows the nearest face only. Once the tool's surface is past the middle of a
// structure thinner than the aura — a plate or a nerve one voxel thick — the nearest face at a root
// inside it is the far one: its normal points on through the structure, the root's reading shrinks
// as the tool pushes on, and once the root leaves through the far face the structure is behind
// it. A stateless reading then loses the contact or pushes the tool through. EntrySide remembers,
// per satellite, the face its root came in through (its outward normal n_e) and the deepest root
// reading on that side (D = max (m − φ(root))), and while the root is past the middle it reads
//
//   depth_e = 2·D − (m − φ(root)),   x = depth_e + δ·max(0, −n_e·s),   along n_e:
//
// on a plate of thickness h entered squarely D = h/2, so depth_e is the root's depth below the
// entry face, h/2 + u at u past the middle inside and h + (φ − m) beyond the far face; it grows
// while the tool pushes on and equals the root reading at the middle, so nothing jumps there.
//
// States: none → inside when the root enters the band (φ(root) ≤ m), n_e its normal then. Inside,
// a root normal within 45° of n_e is the same side: n_e follows it (a root sliding under a curved
// face turns n_e gradually) and D grows; more than 45° off is past the middle. A root that leaves
// the band on the entry side (its normal within 90° of n_e) forgets; one that leaves on the far
// side stays remembered until it is more than δ beyond the band or turns back to the entry side.
// A root that moved more than kForgetJump_m since the last update (the model was evaluated at an
// unrelated pose) forgets first. noexcept; allocation free.

#include "haptics/geometry_types.h"

namespace hapnav::haptics {

class EntrySide {
 public:
  /// A root farther than this from where it was at the last update forgets its entry side, m:
  /// ten times the largest step of a tool at 0.05 m/s in a 1 kHz tick.
  static constexpr double kForgetJump_m = 0.5e-3;
  /// cos 45°: a root normal closer than this to n_e is on the entry side.
  static constexpr double kSameSideCos = 0.70710678118654752;

  /// Whether a root is remembered (the satellite must be read even where culling would skip it).
  bool active() const noexcept { return state_ != State::kNone; }
  void Forget() noexcept { state_ = State::kNone; }

  /// Updates the memory with this update's root reading — root position root_W, φ(root) = phi_m
  /// and its unit normal n_root, the satellite's outward unit normal s, margin m and aura δ — and,
  /// past the middle, sets *x (m) and *n (unit) to the reading above and returns true; otherwise
  /// leaves them and returns false.
  bool Update(const Vec3& root_W, double phi_m, const Vec3& n_root, const Vec3& s, double margin_m, double aura_m,
              double* x, Vec3* n) noexcept;

 private:
  enum class State : unsigned char { kNone, kInside, kBeyond };
  State state_ = State::kNone;
  Vec3 n_entry_W_ = Vec3::Zero();
  Vec3 last_root_W_ = Vec3::Zero();
  double deepest_m_ = 0.0;
};

}  // namespace hapnav::haptics
