#pragma once
// Offscreen rendering of the surgical view (docs/design.md §8): triangle meshes drawn with OpenGL ≥ 3.3
// core through a headless EGL context into a framebuffer object, read back as colour, metric depth
// and object ids.
//
// Projection: the pinhole model of perception/pinhole_camera.h exactly. A point p_C in front of
// the camera lands at pixel u = fx·x/z + cx, v = fy·y/z + cy, with integer (u, v) at pixel centres;
// the renderer samples each pixel at its centre, so a vertex that ProjectToPixel maps to (u, v)
// is rasterised there (to the rasteriser's sub-pixel precision, 1/256 px on llvmpipe).
//
// Shading: Lambert plus ambient plus a white Blinn–Phong highlight under one light fixed to the
// camera (as a microscope's or an endoscope's), in the camera frame C:
//   colour = clamp(s · [(ambient + (1 − ambient)·max(0, n·l)) · albedo'
//                       + (1 − ambient) · k_s · (m + 8)/8 · max(0, n·h)^m · max(0, n·l)], 0, 1)
//   s = intensity · (falloff_reference_m / |p_C|)²   (falloff on; else s = intensity)
// with l = LightConfig::direction_C (unit), h the unit half vector between l and the direction
// to the camera −p_C/|p_C|, k_s = Material::specular, m = ShininessFromRoughness(roughness) (the
// (m + 8)/8 factor keeps the highlight's energy about constant as it narrows), albedo' the
// object's albedo times a deterministic surface noise (RenderObject::texture_noise), and n the
// surface normal: the interpolated, area-weighted vertex normal (RenderObject::smooth_shading,
// the default: no creases between the facets of a tube), or the flat triangle normal, either
// turned toward the camera. The inverse-square falloff stands for the microscope's lamp at the
// lens: a surface at falloff_reference_m receives `intensity`, one 10 % farther 17 % less.
// Written linearly to 8 bits: no gamma encoding, so scaling `intensity` scales the unclamped pixel
// values by the same factor. Then sensor noise (LightConfig::sensor_noise_levels): a Gaussian
// of that σ in 8-bit levels added to every channel of every pixel, rounded and clipped to
// [0, 255], drawn from a hash of (sensor_noise_seed, pixel, channel) — the same seed gives the
// same noise, frame after frame.
//
// Faces: a closed, consistently oriented mesh (haptics::AnalyzeTopology(mesh).watertight()) is
// drawn one-sided — only the faces whose outside (by the sign of its SignedVolume) looks at the
// camera — which halves the work; a camera inside such a mesh, or a near plane cutting it, sees
// through it. Open meshes are drawn two-sided.
//
// Depth precision: a 32-bit float depth buffer with the usual projective mapping
// d = f/(f−n) · (1 − n/z) ∈ [0, 1], linearised on readback to z = f·n / (f − d·(f − n)). One unit
// of float rounding in d (2⁻²⁴ for d ∈ [½, 1)) moves z by δz ≈ 2⁻²⁴ · (f − n) · z² / (f · n): about
// 0.12 µm at z = 0.1 m with near 5 mm, far 1 m. Keep near as large as the scene allows.
//
// Determinism: the same objects, camera and light (noise seed included) give the same bytes on the
// same machine (the texture noise is a hash of the object-frame surface position, the sensor noise
// one of the seed and the pixel; nothing depends on time or a random generator's state).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "haptics/triangle_mesh.h"
#include "perception/pinhole_camera.h"
#include "perception/rendered_view.h"

namespace hapnav::perception {

/// Specular part of a surface's reflectance (its diffuse part is RenderObject::albedo).
struct Material {
  /// k_s ∈ [0, 1]: peak share of white light the highlight reflects, before the lobe's
  /// normalisation; 0 = matte (no highlight). Wet tissue under a microscope: 0.1–0.3.
  float specular = 0.0f;
  /// ∈ [0.05, 1]: the lobe's width; shininess m = 2/roughness² − 2 (Beckmann's slope σ to Phong's
  /// exponent): 0.3 → m = 20 (a highlight ≈ 25° wide in n·h), 1 → m = 0 (no lobe at all).
  float roughness = 0.5f;
};

/// Blinn–Phong exponent m = 2/r² − 2 of a roughness r ∈ [0.05, 1].
float ShininessFromRoughness(float roughness);

/// One mesh of the scene.
struct RenderObject {
  /// The surface, vertices in the object frame O (metres). Need not be closed.
  haptics::TriangleMesh mesh;
  /// Pose of the object frame in the world; changed later by OffscreenRenderer::SetObjectPose.
  Pose X_WO = Pose::Identity();
  /// Linear reflectance per channel (R, G, B), each in [0, 1].
  Eigen::Vector3f albedo = Eigen::Vector3f(0.8f, 0.6f, 0.55f);
  /// The id written to RenderedView::object_ids, ≥ 1 and unique within a scene.
  std::uint16_t object_id = 1;
  /// Amplitude a ∈ [0, 1] of a procedural colour noise fixed to the surface: each channel's albedo
  /// is multiplied by 1 + a·s, s ∈ [−1, 1] a trilinear blend of per-lattice-point hashes of the
  /// object-frame position (value noise), independent per channel. 0 = flat colour.
  float texture_noise = 0.0f;
  /// Lattice spacing of that noise in the object frame (metres, > 0): its feature size.
  float texture_cell_m = 1e-3f;
  /// Specular highlight; the default is matte.
  Material material;
  /// true: shade with interpolated vertex normals (smooth); false: flat per triangle.
  bool smooth_shading = true;
};

/// Light and background of a frame.
struct LightConfig {
  /// Scales the light (ambient and direct alike), ≥ 0; 1 = a surface facing the light shows its
  /// albedo. ±10 % here is the lighting change the labelling tests use.
  float intensity = 1.0f;
  /// Share of the light that is ambient, in [0, 1]; the rest is Lambertian from direction_C.
  float ambient = 0.25f;
  /// Direction from the surface toward the (distant) light in the camera frame C (x right, y down,
  /// z forward); need not be unit, must not be zero. Default: a headlight from just above and left
  /// of the lens.
  Vec3 direction_C = Vec3(-0.2, -0.3, -1.0);
  /// Colour of pixels where no surface is drawn, linear RGB in [0, 1] (not scaled by intensity).
  Eigen::Vector3f background = Eigen::Vector3f(0.05f, 0.05f, 0.08f);
  /// m, finite, ≥ 0: distance from the lens at which the light gives `intensity`, falling off as
  /// its inverse square (the lamp at the lens); 0 = no falloff (a distant light).
  float falloff_reference_m = 0.0f;
  /// σ of the sensor noise, 8-bit levels, ∈ [0, 64]; 0 = none. Added after shading (see above).
  float sensor_noise_levels = 0.0f;
  /// Seed of the sensor noise: the same seed, the same noise.
  std::uint64_t sensor_noise_seed = 1;

  /// Throws std::invalid_argument "LightConfig: FIELD must be RULE, got VALUE" for a value outside
  /// the ranges above.
  void Validate() const;
};

/// Renders a scene of meshes for a pinhole camera of a fixed image size.
///
/// Owns its EglContext (perception/egl_context.h), a framebuffer object (RGBA8 colour, R16UI ids,
/// 32-bit float depth), the shaders and the uploaded meshes. Every method makes the renderer's
/// context current on the calling thread, so several renderers may alternate on one thread; a
/// renderer must not be used from two threads at once. Movable, not copyable; a moved-from
/// renderer may only be destroyed or assigned to.
class OffscreenRenderer {
 public:
  /// Creates the context and a width × height framebuffer (pixels, each in [1, 16384]).
  /// Throws std::invalid_argument on a bad size, naming it; std::runtime_error when EGL or OpenGL
  /// fails (see EglContext) or the framebuffer or shaders cannot be made.
  OffscreenRenderer(int width, int height);
  ~OffscreenRenderer();
  OffscreenRenderer(OffscreenRenderer&&) noexcept;
  OffscreenRenderer& operator=(OffscreenRenderer&&) noexcept;
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  int width() const;
  int height() const;
  /// GL_RENDERER of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  const std::string& gl_renderer() const;

  /// Replaces the scene: uploads every mesh (the previous ones are freed) and checks which are
  /// closed (O(T log T) per mesh of T triangles; see "Faces" above). Throws
  /// std::invalid_argument naming the object (by index and id) when a mesh is invalid (see
  /// haptics::ValidateMesh) or has more than 2³¹ − 1 indices, an id is 0 or repeated, the pose is
  /// not finite, albedo is outside [0, 1], texture_noise outside [0, 1], texture_cell_m not
  /// positive, material.specular outside [0, 1] or material.roughness outside [0.05, 1]; the
  /// scene is then unchanged.
  void SetObjects(std::vector<RenderObject> objects);

  /// Moves one object (a tool, pulsating tissue) without re-uploading its mesh. Throws
  /// std::invalid_argument when no object has `object_id` or X_WO is not finite.
  void SetObjectPose(std::uint16_t object_id, const Pose& X_WO);

  /// Draws the scene seen by `camera` and reads back all three images (fresh matrices each call).
  /// Surfaces nearer than camera.near_m or beyond camera.far_m are clipped. Throws
  /// std::invalid_argument when the camera is invalid (PinholeCamera::Validate) or its image size
  /// differs from the renderer's, naming both sizes, or when `light` is (LightConfig::Validate);
  /// std::runtime_error on an OpenGL error.
  RenderedView Render(const PinholeCamera& camera, const LightConfig& light);

  /// As Render, but writes into `view`, reusing its matrices' memory when they already have the
  /// renderer's size and type and are continuous (fresh matrices cost page faults: ~8 ms a
  /// 640×480 frame on the CI machine). The pixels are overwritten in place, so clone what must
  /// outlive the next call. Same throws as Render; on a throw `view` is unchanged or partly
  /// overwritten.
  void RenderInto(const PinholeCamera& camera, const LightConfig& light, RenderedView& view);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hapnav::perception
