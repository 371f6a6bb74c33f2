#pragma once
// Force models: satellite distances → one force and torque on the tool (paper §3-3, Fig. 4(b);
// docs/design.md §4). Every model reads the same kind of satellites and the same field, so that they can
// be compared on one trajectory.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "haptics/carried_bounds.h"
#include "haptics/culling_clusters.h"
#include "haptics/distance_field.h"
#include "haptics/entry_side.h"
#include "haptics/mapping_function.h"
#include "haptics/satellite_layout.h"
#include "haptics/stalk_march.h"
#include "haptics/tool_shape.h"
#include "haptics/tool_surface_distance.h"

namespace hapnav::haptics {

/// The force models of docs/design.md §4.
enum class ForceModelKind {
  kMaxNormal,  ///< the paper's: F = max_i|f_i| · Σf_i/|Σf_i| (net-limited, see ForceModel)
  kSum,        ///< Voxmap-PointShell (McNeely et al. 1999): F = Σf_i
  kVps10,      ///< VPS averaging: F = Σf_i / max(1, N_c/10)
  kMean,       ///< normalised by contacts (Renz et al. 2001): F = Σf_i / N_c
  /// Voxmap-PointShell proper (McNeely et al. 1999): F = Σf_i over a point shell on the whole tool
  /// surface (MakePointShell), each point's tangent-plane force (see ForceModel); margin 0
  kSurfaceSum,
  kSurfaceMean,  ///< as kSurfaceSum, normalised by contacts: F = Σf_i / N_c (Renz et al. 2001)
  kTipProbe,     ///< one point at the tool tip (Ruspini et al. 1997)
  /// The max-normal rule in the limit of infinitely many satellites: per object of the region,
  /// the penetration of the continuous aura, x = m + δ − min φ over the tool's real surface, along
  /// the field normal at that nearest point; objects combine by max_normal's rule. No gaps.
  kContinuousAura,
};

std::string_view ToString(ForceModelKind kind);
std::optional<ForceModelKind> ParseForceModelKind(std::string_view name);
/// All eight, in the order above.
const std::array<ForceModelKind, 8>& AllForceModels();
/// Their names in that order, comma-separated ("max_normal, sum, …"), for messages and help.
std::string ForceModelNames();

/// The per-satellite state of the last update, in world coordinates.
struct SatelliteState {
  Vec3 p_W = Vec3::Zero();
  double penetration_m = 0.0;    ///< x_i = max(0, m − φ(p_i)), or its crossed-medial replacement
  Vec3 normal_W = Vec3::Zero();  ///< n_i (unit, out of the region), zero when not in contact
  Vec3 force_W = Vec3::Zero();   ///< f_i = g(x_i) n_i
  bool crossed = false;          ///< the thin-structure rule replaced this satellite's reading
  bool in_bounds = true;         ///< false where φ was a field's lower bound
};

/// The result of one update.
struct ForceResult {
  Vec3 force_W = Vec3::Zero();         ///< N, on the tool, world coordinates
  Vec3 torque_W = Vec3::Zero();        ///< N·m about the tool frame origin (the tip), world coordinates
  int contacts = 0;                    ///< N_c: satellites with x_i > 0
  double max_satellite_force_N = 0.0;  ///< max_i |f_i|
  double net_force_N = 0.0;            ///< |Σ f_i|
  bool opposed = false;                ///< |Σf_i| < max_i|f_i|: contributions oppose (tool between regions)
  int crossed = 0;                     ///< satellites handled by the thin-structure rule
  int out_of_bounds = 0;               ///< satellites read that read a field's lower bound
  bool fault = false;                  ///< a non-finite pose or reading: the force was set to zero
  int field_queries = 0;               ///< distance-field evaluations this update took
  Vec3 sum_force_W = Vec3::Zero();     ///< Σf_i before the model's scaling, N (ForceModel::FromReadings)
  Vec3 sum_torque_W = Vec3::Zero();    ///< its torque about the tip, N·m
};

/// One force model with its own satellites. Construction allocates; Evaluate does not.
///
/// Rules for the hard cases of docs/design.md §4:
///  - Opposed contacts: the paper's max-normal magnitude is limited to the net force,
///    |F| = min(max_i|f_i|, |Σf_i|), along Σf_i. Where contributions cancel (a tool centred between
///    two nerves), the force fades continuously to zero instead of taking a full magnitude along an
///    ill-conditioned direction; `opposed` reports the case.
///  - Thin structures: a satellite whose field normal points the same way as its own aura
///    normal (c_i = n_i·s_i > 0) has the region *behind* it as seen from the tool: it crossed the
///    region's medial axis, or passed right through a structure thinner than the aura. Its direct
///    reading would pull the tool into the region, or lose the region altogether. For such a
///    satellite (inside, or outside within m + δ of the region) the reading from its stalk — the
///    segment from its root on the tool surface out to it — is taken as well: the first point
///    where the ray root + t·s_i reaches the level φ = m (StalkMarch: tangent-plane and secant
///    steps, at most kStalkTraceSteps of them, giving up once the ray moves away from the
///    surface — past its closest approach, exact for convex regions) gives
///    x_stalk = (δ − t_hit)·(−n_hit·s_i), which equals the direct reading on a flat face, grows
///    monotonically while the tool pushes on through a thin nerve, and fades to zero at grazing
///    incidence (no jump); a root already inside gives
///    x_stalk = m − φ(root) + δ|n_root·s_i|. The stalk is read for every satellite inside the
///    region and for those outside with the region behind them (c_i > 0) whose stalk reaches the
///    level φ = m within their reach (φ(p_i) < m + L·δ, L the field's Lipschitz bound), and
///    x_i = max(x_direct, x_stalk) for a satellite with the region behind it (c_i ≥
///    kStalkBlendCosine; from c_i = 0 up to there the stalk's excess is ramped in linearly in c_i,
///    so nothing jumps where c_i changes sign — on a voxel staircase a ray grazing one face may
///    meet the next head-on); with the region in front (c_i ≤ 0, inside) the stalk's excess is
///    ramped in over the first kStalkBlend_m of direct depth, so a satellite entering a curved
///    face starts from zero. Normal: with the region behind the stalk's normal, the face that
///    meets the tool, blended in from the direct normal reflected (n_i − 2c_i s_i, which is also
///    the normal when the stalk finds nothing) over the same ramp; otherwise the direct normal
///    turning to the stalk's as x_stalk − x_direct grows from 0 to kStalkBlend_m (near a medial
///    axis the direct normal is ill-defined while the stalk's is not).
///    Satellites outside the region and facing it (the approach) pay nothing.
///  - Past the middle of a thin structure: each satellite remembers the face its root came in
///    through (EntrySide, haptics/entry_side.h) and, once its root's normal has turned more than
///    45° from that face's, reads the root's depth below the entry face along its normal instead
///    (x = 2D − (m − φ(root)) + δ·max(0, −n_e·s_i)), also beyond the far face until the root is an
///    aura past it. So Evaluate depends on the poses of earlier calls on the same field; a root
///    that jumps, a new field or ForgetEntrySides() forgets. Remembered satellites are never culled.
///  - Culling (exact): φ at a few reference points on the tool axis bounds φ at every satellite
///    (L-Lipschitz, DistanceField::lipschitz_bound); satellites that cannot reach m + δ are not
///    evaluated and read as no contact, with `in_bounds` true. Sets of kMinPointsForClusters or
///    more are first culled by clusters (CullingClusters): φ at a cluster's centre, less L times
///    its radius, bounds φ at its members and along their stalks, so a cluster whose bound reaches
///    m + δ is skipped whole. A cluster whose members the reference points already rule out (the
///    bound from each reference to the cluster's farthest member) is skipped without reading its
///    centre: far from the region an update costs its reference readings only. Either way a
///    culled satellite is one whose reading would add nothing.
///  - Carried culling (exact): on a field with a shape number (DistanceField::state; a union of
///    marked objects has one while they share a frame) every bound and direct reading of an update
///    is kept for the next (haptics/carried_bounds.h), less L times how far the satellites can have
///    moved since. A satellite (or a whole cluster) whose carried bound reaches m + L·δ reads
///    φ ≥ m + L·δ: no force and no stalk, so it is left out, and an update whose satellites are all
///    left out reads no reference. The forces, contacts and entry sides are those of the culling
///    above, to the bit; `out_of_bounds` and `field_queries` count only the satellites read.
///  - Point shells (kSurfaceSum, kSurfaceMean): each point p_i of the tool's surface, with inward
///    normal −s_i, reads VPS's tangent-plane force (McNeely et al. 1999, §4): the plane
///    perpendicular to −s_i through the region's surface point nearest p_i, q_i = p_i − φ(p_i)·n_i;
///    the point's depth below it, d_i = (q_i − p_i)·(−s_i) = −φ(p_i)·(n_i·(−s_i)), gives
///    f_i = g(d_i)·(−s_i) when d_i > 0. The direction is the tool's own normal (VPS's answer to
///    voxel normals); a point whose surface faces away from the region (n_i·s_i ≥ 0) adds nothing.
///    VPS puts the plane through the centre of the surface voxel the point is in; the field's
///    nearest surface point plays that role, so the force starts at the region's surface.
///  - Leaving a field: fields return a lower bound ≥ their padding outside their boxes, so
///    x_i = 0 there and nothing jumps at the border.
class ForceModel {
 public:
  /// Steps along a satellite's stalk (thin-structure rule; the march is StalkMarch's).
  static constexpr int kStalkTraceSteps = StalkMarch::kTraceSteps;
  /// Depth difference over which a satellite's normal turns from the direct to the stalk reading.
  static constexpr double kStalkBlend_m = 0.1e-3;
  /// c_i = n_i·s_i over which a satellite with the region behind it takes its stalk in: the stalk's
  /// excess and normal are ramped in from c_i = 0 (where the direct reading holds) to this value.
  static constexpr double kStalkBlendCosine = 0.1;
  /// continuous_aura: the φ window (m) over which an object's normal is blended near its minimum
  /// over the tool's surface sample. The blended direction turns at most as fast as the weights
  /// change, ≈ 2L/w per mm of travel (L the field's Lipschitz bound), so a wide window keeps it
  /// steady where the minimum switches sides (a concave corner: 192 °/mm at w = 0.1 mm, 33 °/mm at
  /// 0.3 mm, under 8 °/mm at 1 mm on the direction suite), while the magnitude stays the minimum's.
  static constexpr double kContinuousAuraBlend_m = 1e-3;

  /// `margin_m` ≥ 0 is the field margin m. Surface and tip models force aura and margin to 0 by
  /// the satellites they are given. Throws std::invalid_argument for an empty satellite set or a
  /// bad margin.
  ForceModel(ForceModelKind kind, SatelliteSet satellites, MappingFunction mapping, double margin_m);
  /// The continuous-aura model (kContinuousAura) of `tool` with aura δ = aura_m ≥ 0 and margin
  /// m ≥ 0: for each object k of the field (DistanceField::part) whose φ over the tool's surface
  /// sample (ToolSurfaceDistance) falls below m + δ, at its nearest point q_k: x_k = m + δ − φ_k(q_k),
  /// f_k = g(x_k) n_k. The direction n_k is the field normal near the minimum, blended over the
  /// sample points p whose φ is within w = kContinuousAuraBlend_m of it, with weights
  /// (1 − (φ(p) − φ_k(q_k))/w)²: each normal ∇φ_k(p)/|∇φ_k(p)| reflected to n − 2c s where
  /// c = n·s > 0, s the tool surface's normal at p (the region lies behind that surface point: a
  /// thin structure the tool has pushed past its medial axis; the face that meets the tool is the
  /// other one). A point's weight falls to 0 as its φ leaves the window, so n_k turns continuously
  /// when the minimum passes from one sample point to another (or spreads over a flat contact)
  /// instead of jumping; f_k acts at the weights' mean point. Then F = min(max_k|f_k|, |Σf_k|)·
  /// Σf_k/|Σf_k| and τ = the same scaling of Σ (q_k − tip)×f_k.
  /// With one object this is g(m + δ − tool distance) along the nearest point's normal: the
  /// paper's max-normal magnitude for satellites covering the whole aura, so it neither depends
  /// on a satellite count nor has gaps between satellites. satellite_states() is empty; contacts
  /// counts objects. Throws std::invalid_argument for an invalid tool or a bad aura or margin.
  ForceModel(const ToolShape& tool, double aura_m, MappingFunction mapping, double margin_m);

  /// Evaluates at tool pose X_WT against `field`, after the poses of the earlier calls on the same
  /// field (the entry sides, above). noexcept; allocates nothing; a non-finite pose or field
  /// reading yields zero force with `fault` set.
  ForceResult Evaluate(const Pose& X_WT, const DistanceField& field) noexcept;
  /// What Evaluate would return, bit for bit, given `readings`: the Evaluate result, at the same
  /// pose and field, of a model with the same satellites, mapping and margin (SameReadings). Such
  /// models differ only in the final scaling of Σf_i, which this applies to readings'
  /// sum_force_W / sum_torque_W, so a comparison of the four aura models (or of the two surface
  /// models) reads its satellites once. satellite_states() is not updated. noexcept; allocates
  /// nothing.
  ForceResult FromReadings(const ForceResult& readings) const noexcept;

  ForceModelKind kind() const { return kind_; }
  const SatelliteSet& satellites() const { return satellites_; }
  const MappingFunction& mapping() const { return mapping_; }
  double margin_m() const { return margin_m_; }
  /// Forgets every satellite's entry side (haptics/entry_side.h): the next Evaluate reads as a
  /// model that has seen no earlier pose. Evaluate forgets by itself when the field changes or a
  /// root jumps; call this between unrelated runs on one field. noexcept.
  void ForgetEntrySides() noexcept;
  /// Per-satellite states of the last Evaluate, same order as satellites().points (the positions
  /// of satellites the culling skipped are filled in here, O(N)).
  std::span<const SatelliteState> satellite_states() const;
  /// kContinuousAura: the least φ over its tool-surface sample at the last Evaluate (m), when some
  /// object of the field came within the reach m + δ and none was left out. Each object's minimum
  /// there is ToolSurfaceDistance's exact one, so this is ToolSurfaceDistance::operator() of the
  /// same tool, pose and field, to the bit (a reader of both, the scenario run, reads it once).
  /// Otherwise, and for the other kinds: none.
  std::optional<double> last_surface_minimum_m() const noexcept {
    return surface_minimum_valid_ ? std::optional<double>(surface_minimum_m_) : std::nullopt;
  }

 private:
  // Evaluate for kContinuousAura.
  ForceResult EvaluateContinuousAura(const Pose& X_WT, const DistanceField& field) noexcept;
  // The steps of Evaluate for the satellite and point models, in order. CullSatellites keeps the
  // satellites whose Lipschitz bound from the tool axis's reference points (and their clusters')
  // lets them reach m + δ, or that remember an entry side, in active_ and returns their count;
  // ReadDirect reads φ and the normal at each and decides which need their stalk; MarchStalks
  // marches those stalks in lockstep; CombineReadings takes each satellite's reading (direct,
  // stalk, entry side, or VPS's tangent plane), maps it through g and sums forces and torques into
  // `out` for Aggregate.
  // `carried` (CarriedFor; null: none) adds the satellites' carried bounds: a satellite whose
  // bound reaches m + L·δ is left out without the references being read (see CarriedFor), and
  // every bound and direct reading of this update is kept there.
  std::size_t CullSatellites(const Pose& X_WT, const DistanceField& field, CarriedBounds::Part* carried,
                             ForceResult* out) noexcept;
  void ReadDirect(const Pose& X_WT, const DistanceField& field, std::size_t active, CarriedBounds::Part* carried,
                  ForceResult* out) noexcept;
  // The satellites' carried bounds on `field` at X_WT (haptics/carried_bounds.h), or null where
  // nothing may be carried: a field without a shape number, a set too small for culling, or a
  // silent level m + L·δ not below the field's floor. A satellite whose carried bound reaches that
  // level reads φ ≥ m + L·δ: x = m − φ ≤ −L·δ, so it gives no force and needs no stalk (both need
  // x > −L·δ): leaving it out changes no sum, contact count or entry side, and the update is the
  // one the references alone give, to the bit.
  CarriedBounds::Part* CarriedFor(const Pose& X_WT, const DistanceField& field) noexcept;
  void MarchStalks(const Pose& X_WT, const DistanceField& field, std::size_t active, ForceResult* out) noexcept;
  void CombineReadings(const Pose& X_WT, std::size_t active, ForceResult* out) noexcept;
  // The model's scaling of out->sum_force_W / sum_torque_W (given contacts and
  // max_satellite_force_N) into force_W, torque_W, net_force_N, opposed and fault.
  void Aggregate(ForceResult* out) const noexcept;
  // A satellite's direct reading: its aura normal s_i, x_direct = m − φ(p_i), n_i, c_i = n_i·s_i,
  // and whether the thin-structure rule reads its stalk too.
  struct DirectReading {
    Vec3 s_W = Vec3::Zero();
    Vec3 n = Vec3::Zero();
    double x = 0.0;
    double c = 0.0;
    bool stalk = false;
  };

  static constexpr std::size_t kMaxReferences = 8;
  static constexpr std::size_t kMinPointsForCulling = 8;
  // Sets this large are also culled by clusters of at most kClusterSize satellites.
  static constexpr std::size_t kMinPointsForClusters = 64;
  static constexpr std::size_t kClusterSize = 16;

  ForceModelKind kind_;
  SatelliteSet satellites_;
  MappingFunction mapping_;
  double margin_m_;
  mutable std::vector<SatelliteState> states_;  // p_W set on reading; satellite_states() fills the rest
  Pose states_pose_ = Pose::Identity();         // the pose of the last update
  std::size_t read_count_ = 0;                  // satellites read in the last update: active_[0, n)
  int remembered_count_ = 0;                    // satellites whose EntrySide is active
  // Scratch of Evaluate, sized at construction: the satellites the culling keeps, their direct
  // readings and stalk marches (by position in active_), and the marches still running.
  std::vector<std::size_t> active_;
  std::vector<DirectReading> direct_;
  std::vector<StalkMarch> marches_;
  // Per satellite, the side its root entered a region from, and the field it was read on.
  std::vector<EntrySide> entry_;
  const DistanceField* entry_field_ = nullptr;
  std::vector<std::size_t> marching_;
  // Scratch of Evaluate: the points of one batch of field readings and what they read (one per
  // satellite or cluster centre; for kContinuousAura, per point of an object's window).
  std::vector<Vec3> query_W_;
  std::vector<FieldSample> reading_;
  std::vector<double> query_phi_;
  std::vector<Vec3> references_T_;  // culling reference points on the tool axis
  std::vector<double> reach_;       // |p_i − ref_r|, satellite-major
  CullingClusters clusters_;        // empty below kMinPointsForClusters
  // Per cluster and reference, max over its members of reach_ (cluster-major): the reference's
  // bound on the cluster, never above any member's own bound (the same floats, so exactly).
  std::vector<double> cluster_reach_;
  std::vector<std::size_t> cluster_read_;      // scratch: the clusters whose centre is read
  std::vector<std::uint8_t> in_live_cluster_;  // scratch: per cluster, not ruled out
  // The satellites' carried bounds (one field at a time), and per cluster a carried bound of every
  // member (from the references or the centre) and the least of its members' own, as stamps.
  CarriedBounds carried_;
  std::vector<double> cluster_stamp_;
  std::vector<double> cluster_least_;
  std::vector<std::size_t> cluster_of_;  // per satellite, its cluster
  // kContinuousAura: the tool's surface sample and the per-object nearest points of an update.
  static constexpr std::size_t kMaxContinuousObjects = 256;
  std::optional<ToolSurfaceDistance> surface_;
  std::vector<ToolSurfaceDistance::PartNearest> nearest_;
  std::vector<ToolSurfaceDistance::PointReading> window_;  // one object's points near its minimum
  double surface_minimum_m_ = 0.0;                         // last_surface_minimum_m()
  bool surface_minimum_valid_ = false;
};

/// What every model of a comparison shares: the tool, the main layout, the mapping and margin.
/// The point-shell spacing where no voxel spacing applies (an exact field): 0.25 mm, the bundled
/// anatomy's voxel size.
constexpr double kDefaultPointShellSpacing_m = 0.25e-3;

struct HapticsConfig {
  ToolShape tool;
  LayoutConfig layout;
  MappingFunction mapping;
  double margin_m = 0.0;
  /// The surface models' point-shell spacing (MakePointShell): a point per surface voxel when it
  /// is the field's voxel spacing, which is what the scenario and curve runs give unless told.
  double pointshell_spacing_m = kDefaultPointShellSpacing_m;
};

/// The model `kind` for `config`: the satellite models use config.layout; the surface models the
/// point shell of config.pointshell_spacing_m (MakePointShell); kTipProbe one tip point with no
/// aura; kContinuousAura config.tool with config.layout's aura and config.margin_m. Surface and
/// tip models get margin 0 (no pre-contact force, docs/design.md §4).
ForceModel MakeForceModel(ForceModelKind kind, const HapticsConfig& config);

/// Whether MakeForceModel, from one HapticsConfig, gives models `a` and `b` the same satellites,
/// mapping and margin, so that one's Evaluate result serves the other through
/// ForceModel::FromReadings: kMaxNormal, kSum, kVps10 and kMean (config.layout, config.margin_m)
/// read alike, as do kSurfaceSum and kSurfaceMean (the surface layout, margin 0).
bool SameReadings(ForceModelKind a, ForceModelKind b);

}  // namespace hapnav::haptics
