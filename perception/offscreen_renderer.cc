#include "perception/offscreen_renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <climits>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

#include "haptics/config_check.h"
#include "perception/egl_context.h"

namespace hapnav::perception {
namespace {

// Object space → camera frame C (p_C, for shading) and → clip space (for rasterisation).
constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 p_O;
layout(location = 1) in vec3 n_O;
uniform mat4 clip_from_object;
uniform mat4 camera_from_object;
out vec3 p_C;
out vec3 n_C;
out vec3 surface_O;
void main() {
  p_C = (camera_from_object * vec4(p_O, 1.0)).xyz;
  n_C = mat3(camera_from_object) * n_O;
  surface_O = p_O;
  gl_Position = clip_from_object * vec4(p_O, 1.0);
}
)";

// Lambert + ambient + Blinn–Phong with the flat normal from screen-space derivatives (exact for a
// planar triangle) turned toward the camera, or the interpolated vertex normal on that side;
// value noise hashed from the object-frame position; the light's inverse-square falloff.
constexpr const char* kFragmentShader = R"(#version 330 core
in vec3 p_C;
in vec3 n_C;
in vec3 surface_O;
uniform vec3 albedo;
uniform bool smooth_normals;
uniform float specular;
uniform float shininess;
uniform float falloff_reference_m;
uniform float noise_amplitude;
uniform float noise_cells_per_m;
uniform uint object_id;
uniform vec3 to_light_C;
uniform float intensity;
uniform float ambient;
layout(location = 0) out vec4 colour;
layout(location = 1) out uint id;

// MurmurHash3's 32-bit finaliser: a bijective avalanche of the bits.
uint Avalanche(uint h) {
  h ^= h >> 16; h *= 0x85ebca6bu;
  h ^= h >> 13; h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return h;
}

// Three independent values in [-1, 1) at lattice point c.
vec3 LatticeValues(ivec3 c) {
  uint h = Avalanche(uint(c.x) ^ Avalanche(uint(c.y) ^ Avalanche(uint(c.z) ^ 0x2545f491u)));
  uvec3 v = uvec3(Avalanche(h ^ 1u), Avalanche(h ^ 2u), Avalanche(h ^ 3u)) >> 8u;
  return vec3(v) * (2.0 / 16777216.0) - 1.0;
}

vec3 ValueNoise(vec3 p) {
  vec3 cell = floor(p);
  vec3 t = p - cell;
  t = t * t * (3.0 - 2.0 * t);
  ivec3 c = ivec3(cell);
  vec3 x00 = mix(LatticeValues(c), LatticeValues(c + ivec3(1, 0, 0)), t.x);
  vec3 x10 = mix(LatticeValues(c + ivec3(0, 1, 0)), LatticeValues(c + ivec3(1, 1, 0)), t.x);
  vec3 x01 = mix(LatticeValues(c + ivec3(0, 0, 1)), LatticeValues(c + ivec3(1, 0, 1)), t.x);
  vec3 x11 = mix(LatticeValues(c + ivec3(0, 1, 1)), LatticeValues(c + ivec3(1, 1, 1)), t.x);
  return mix(mix(x00, x10, t.y), mix(x01, x11, t.y), t.z);
}

void main() {
  vec3 n = cross(dFdx(p_C), dFdy(p_C));
  float len = length(n);
  n = len > 0.0 ? n / len : -normalize(p_C);
  if (dot(n, p_C) > 0.0) n = -n;
  if (smooth_normals) {
    float ls = length(n_C);
    if (ls > 0.0) n = dot(n_C, n) < 0.0 ? -n_C / ls : n_C / ls;
  }
  vec3 a = albedo;
  if (noise_amplitude > 0.0) {
    a *= 1.0 + noise_amplitude * ValueNoise(surface_O * noise_cells_per_m);
  }
  float scale = intensity;
  if (falloff_reference_m > 0.0) {
    float d = falloff_reference_m / length(p_C);
    scale *= d * d;
  }
  float n_l = max(dot(n, to_light_C), 0.0);
  vec3 c = scale * (ambient + (1.0 - ambient) * n_l) * a;
  if (specular > 0.0 && n_l > 0.0) {
    vec3 h = normalize(to_light_C - normalize(p_C));
    float lobe = (shininess + 8.0) / 8.0 * pow(max(dot(n, h), 0.0), shininess);
    c += vec3(scale * (1.0 - ambient) * specular * lobe * n_l);
  }
  colour = vec4(clamp(c, 0.0, 1.0), 1.0);
  id = object_id;
}
)";

std::string Hex(unsigned value) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "0x%04x", value);
  return buffer;
}

void ThrowOnGlError(const char* function) {
  const GLenum error = glGetError();
  if (error == GL_NO_ERROR) return;
  while (glGetError() != GL_NO_ERROR) {
  }
  throw std::runtime_error(std::string(function) + ": OpenGL error " + Hex(error));
}

GLuint CompileShader(GLenum stage, const char* source) {
  const GLuint shader = glCreateShader(stage);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    throw std::runtime_error(std::string("OffscreenRenderer: ") + (stage == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                             " shader does not compile: " + log);
  }
  return shader;
}

GLuint LinkProgram() {
  const GLuint vertex = CompileShader(GL_VERTEX_SHADER, kVertexShader);
  GLuint fragment = 0;
  try {
    fragment = CompileShader(GL_FRAGMENT_SHADER, kFragmentShader);
  } catch (...) {
    glDeleteShader(vertex);
    throw;
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, vertex);
  glAttachShader(program, fragment);
  glLinkProgram(program);
  glDeleteShader(vertex);
  glDeleteShader(fragment);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {};
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    glDeleteProgram(program);
    throw std::runtime_error(std::string("OffscreenRenderer: shader program does not link: ") + log);
  }
  return program;
}

// Clip coordinates from the camera frame C (x right, y down, z forward) such that window
// x_w = u + 0.5 and y_w = v + 0.5 for the pinhole pixel (u, v): GL samples pixel centres at
// half-integers, and GL's window row j (counted from GL's "bottom") holds image row v = j, so
// glReadPixels returns image row 0 first. w_clip = z_C; depth d = f/(f−n)·(1 − n/z_C).
Eigen::Matrix4d ProjectionFromCamera(const PinholeCamera& camera) {
  const CameraIntrinsics& k = camera.intrinsics;
  const double n = camera.near_m, f = camera.far_m;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2.0 * k.fx / k.width;
  P(0, 2) = (2.0 * k.cx + 1.0) / k.width - 1.0;
  P(1, 1) = 2.0 * k.fy / k.height;
  P(1, 2) = (2.0 * k.cy + 1.0) / k.height - 1.0;
  P(2, 2) = (f + n) / (f - n);
  P(2, 3) = -2.0 * f * n / (f - n);
  P(3, 2) = 1.0;
  return P;
}

bool InUnitRange(const Eigen::Vector3f& v) { return v.allFinite() && v.minCoeff() >= 0.0f && v.maxCoeff() <= 1.0f; }

// Sensor noise: a standard normal per (seed, pixel, channel) from a counter-based hash (SplitMix64)
// and Box–Muller, so it is the same for the same seed whatever else was rendered before.
std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

void AddSensorNoise(const LightConfig& light, cv::Mat& colour) {
  if (light.sensor_noise_levels <= 0.0f) return;
  const double sigma = light.sensor_noise_levels;
  const std::uint64_t seed = SplitMix64(light.sensor_noise_seed);
  std::uint8_t* bytes = colour.ptr<std::uint8_t>(0);  // continuous (ReadBack)
  const std::size_t count = colour.total() * 3;
  for (std::size_t i = 0; i < count; i += 2) {
    const std::uint64_t h = SplitMix64(seed ^ (i * 0xD1B54A32D192ED03ull));
    const double u1 = (static_cast<double>(h >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = static_cast<double>(SplitMix64(h) >> 11) * 0x1.0p-53;
    const double r = sigma * std::sqrt(-2.0 * std::log(u1));
    const double noise[2] = {r * std::cos(2.0 * M_PI * u2), r * std::sin(2.0 * M_PI * u2)};
    for (std::size_t k = 0; k < 2 && i + k < count; ++k) {
      const long value = std::lround(bytes[i + k] + noise[k]);
      bytes[i + k] = static_cast<std::uint8_t>(value < 0 ? 0 : (value > 255 ? 255 : value));
    }
  }
}

}  // namespace

void LightConfig::Validate() const {
  constexpr haptics::ConfigCheck Require("LightConfig");
  Require.NonNegative("intensity", intensity);
  Require(ambient >= 0.0f && ambient <= 1.0f, "ambient", "in [0, 1]", ambient);
  Require(direction_C.allFinite() && direction_C.norm() != 0.0, "direction_C", "finite and non-zero", direction_C);
  Require(InUnitRange(background), "background", "in [0, 1] per channel", Vec3(background.cast<double>()));
  Require.NonNegative("falloff_reference_m", falloff_reference_m);
  Require(std::isfinite(sensor_noise_levels) && sensor_noise_levels >= 0.0f && sensor_noise_levels <= 64.0f,
          "sensor_noise_levels", "in [0, 64] levels", sensor_noise_levels);
}

float ShininessFromRoughness(float roughness) { return 2.0f / (roughness * roughness) - 2.0f; }

namespace {

std::string Describe(std::size_t index, std::uint16_t id) {
  return "object " + std::to_string(index) + " (id " + std::to_string(id) + ")";
}

void ValidateObjects(const std::vector<RenderObject>& objects) {
  std::vector<bool> seen(65536, false);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const RenderObject& o = objects[i];
    const std::string name = Describe(i, o.object_id);
    const auto fail = [&](const std::string& what) {
      throw std::invalid_argument("OffscreenRenderer::SetObjects: " + name + ": " + what);
    };
    if (o.object_id == 0) fail("object_id 0 is the background; ids start at 1");
    if (seen[o.object_id]) fail("object_id is used by an earlier object");
    seen[o.object_id] = true;
    haptics::ValidateMesh(o.mesh, "OffscreenRenderer::SetObjects: " + name);
    if (o.mesh.triangles.size() > static_cast<std::size_t>(INT_MAX / 3)) fail("too many triangles");
    if (!o.X_WO.matrix().allFinite()) fail("X_WO is not finite");
    if (!InUnitRange(o.albedo)) fail("albedo must lie in [0, 1] per channel");
    if (!(o.texture_noise >= 0.0f && o.texture_noise <= 1.0f)) {
      fail("texture_noise must lie in [0, 1], got " + std::to_string(o.texture_noise));
    }
    if (!std::isfinite(o.texture_cell_m) || o.texture_cell_m <= 0.0f) {
      fail("texture_cell_m must be finite and positive, got " + std::to_string(o.texture_cell_m));
    }
    if (!(o.material.specular >= 0.0f && o.material.specular <= 1.0f)) {
      fail("material.specular must lie in [0, 1], got " + std::to_string(o.material.specular));
    }
    if (!(o.material.roughness >= 0.05f && o.material.roughness <= 1.0f)) {
      fail("material.roughness must lie in [0.05, 1], got " + std::to_string(o.material.roughness));
    }
  }
}

}  // namespace

struct OffscreenRenderer::Impl {
  struct SceneObject {
    GLuint vao = 0, vbo = 0, ebo = 0;
    GLsizei index_count = 0;
    GLenum cull = GL_NONE;     // GL_BACK, GL_FRONT (closed mesh oriented inward) or none (open mesh)
    RenderObject description;  // mesh emptied once uploaded
  };

  EglContext context;  // first member: created first, destroyed last
  int width = 0, height = 0;
  GLuint framebuffer = 0, colour_buffer = 0, id_buffer = 0, depth_buffer = 0;
  GLuint program = 0;
  GLint clip_from_object = -1, camera_from_object = -1, albedo = -1, noise_amplitude = -1, noise_cells_per_m = -1,
        object_id = -1, to_light_C = -1, intensity = -1, ambient = -1, smooth_normals = -1, specular = -1,
        shininess = -1, falloff_reference_m = -1;
  std::vector<SceneObject> objects;

  Impl(int w, int h) : width(w), height(h) {
    try {
      CreateFramebuffer();
      program = LinkProgram();
      const auto location = [&](const char* name) { return glGetUniformLocation(program, name); };
      clip_from_object = location("clip_from_object");
      camera_from_object = location("camera_from_object");
      albedo = location("albedo");
      noise_amplitude = location("noise_amplitude");
      noise_cells_per_m = location("noise_cells_per_m");
      object_id = location("object_id");
      to_light_C = location("to_light_C");
      intensity = location("intensity");
      ambient = location("ambient");
      smooth_normals = location("smooth_normals");
      specular = location("specular");
      shininess = location("shininess");
      falloff_reference_m = location("falloff_reference_m");
      ThrowOnGlError("OffscreenRenderer");
    } catch (...) {
      FreeGl();
      throw;
    }
  }

  ~Impl() {
    try {
      context.MakeCurrent();
      FreeGl();
    } catch (...) {
      // Destroying the context frees its objects anyway.
    }
  }

  void CreateFramebuffer() {
    glGenFramebuffers(1, &framebuffer);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    const auto attach = [&](GLuint& buffer, GLenum format, GLenum attachment) {
      glGenRenderbuffers(1, &buffer);
      glBindRenderbuffer(GL_RENDERBUFFER, buffer);
      glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, buffer);
    };
    // RGBA8 rather than RGB8: RGB8 need not be colour-renderable in GL 3.3; alpha is dropped on
    // readback.
    attach(colour_buffer, GL_RGBA8, GL_COLOR_ATTACHMENT0);
    attach(id_buffer, GL_R16UI, GL_COLOR_ATTACHMENT1);
    attach(depth_buffer, GL_DEPTH_COMPONENT32F, GL_DEPTH_ATTACHMENT);
    const GLenum draw_buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, draw_buffers);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("OffscreenRenderer: framebuffer " + std::to_string(width) + "x" +
                               std::to_string(height) + " is incomplete (status " + Hex(status) + ")");
    }
    glViewport(0, 0, width, height);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    // The projection maps image rows (y down) to GL rows upward, a mirror: a face seen
    // counter-clockwise from outside lands clockwise in GL's window coordinates.
    glFrontFace(GL_CW);
    glDisable(GL_DITHER);
    glDisable(GL_BLEND);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
  }

  static void Free(SceneObject& o) {
    glDeleteVertexArrays(1, &o.vao);
    glDeleteBuffers(1, &o.vbo);
    glDeleteBuffers(1, &o.ebo);
    o.vao = o.vbo = o.ebo = 0;
  }

  void FreeGl() {
    for (SceneObject& o : objects) Free(o);
    objects.clear();
    if (program != 0) glDeleteProgram(program);
    glDeleteRenderbuffers(1, &colour_buffer);
    glDeleteRenderbuffers(1, &id_buffer);
    glDeleteRenderbuffers(1, &depth_buffer);
    glDeleteFramebuffers(1, &framebuffer);
    program = colour_buffer = id_buffer = depth_buffer = framebuffer = 0;
  }

  static SceneObject Upload(RenderObject description) {
    SceneObject o;
    if (haptics::AnalyzeTopology(description.mesh).watertight()) {
      const double volume = haptics::SignedVolume(description.mesh);
      o.cull = volume > 0.0 ? GL_BACK : (volume < 0.0 ? GL_FRONT : GL_NONE);
    }
    // Per vertex: position, then the area-weighted sum of its triangles' normals (the cross
    // product's length is twice the area), normalised in the fragment shader.
    const auto& vertices = description.mesh.vertices;
    std::vector<Vec3> normals(vertices.size(), Vec3::Zero());
    for (const Eigen::Vector3i& t : description.mesh.triangles) {
      const Vec3 n = (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]);
      for (int k = 0; k < 3; ++k) normals[static_cast<std::size_t>(t[k])] += n;
    }
    std::vector<float> positions;
    positions.reserve(6 * vertices.size());
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      const Vec3& v = vertices[i];
      const double len = normals[i].norm();
      const Vec3 n = len > 0.0 ? Vec3(normals[i] / len) : Vec3::Zero();
      positions.insert(positions.end(),
                       {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()),
                        static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())});
    }
    std::vector<GLuint> indices;
    indices.reserve(3 * description.mesh.triangles.size());
    for (const Eigen::Vector3i& t : description.mesh.triangles) {
      indices.insert(indices.end(), {static_cast<GLuint>(t[0]), static_cast<GLuint>(t[1]), static_cast<GLuint>(t[2])});
    }
    glGenVertexArrays(1, &o.vao);
    glBindVertexArray(o.vao);
    glGenBuffers(1, &o.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, o.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(positions.size() * sizeof(float)), positions.data(),
                 GL_STATIC_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                          reinterpret_cast<const void*>(3 * sizeof(float)));
    glEnableVertexAttribArray(1);
    glGenBuffers(1, &o.ebo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, o.ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(GLuint)), indices.data(),
                 GL_STATIC_DRAW);
    glBindVertexArray(0);
    o.index_count = static_cast<GLsizei>(indices.size());
    description.mesh = {};
    o.description = std::move(description);
    return o;
  }

  void Draw(const PinholeCamera& camera, const LightConfig& light) {
    const Eigen::Vector4f background(light.background.x(), light.background.y(), light.background.z(), 1.0f);
    const GLuint no_object[4] = {0, 0, 0, 0};
    const GLfloat far_depth = 1.0f;
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glClearBufferfv(GL_COLOR, 0, background.data());
    glClearBufferuiv(GL_COLOR, 1, no_object);
    glClearBufferfv(GL_DEPTH, 0, &far_depth);

    glUseProgram(program);
    const Eigen::Vector3f to_light = light.direction_C.normalized().cast<float>();
    glUniform3fv(to_light_C, 1, to_light.data());
    glUniform1f(intensity, light.intensity);
    glUniform1f(ambient, light.ambient);
    glUniform1f(falloff_reference_m, light.falloff_reference_m);
    const Eigen::Matrix4d P = ProjectionFromCamera(camera);
    const Pose X_CW = camera.X_WC.inverse();
    for (const SceneObject& o : objects) {
      if (o.index_count == 0) continue;
      const RenderObject& d = o.description;
      const Eigen::Matrix4d X_CO = (X_CW * d.X_WO).matrix();
      const Eigen::Matrix4f clip = (P * X_CO).cast<float>();
      const Eigen::Matrix4f cam = X_CO.cast<float>();
      glUniformMatrix4fv(clip_from_object, 1, GL_FALSE, clip.data());  // Eigen is column-major
      glUniformMatrix4fv(camera_from_object, 1, GL_FALSE, cam.data());
      glUniform3fv(albedo, 1, d.albedo.data());
      glUniform1f(noise_amplitude, d.texture_noise);
      glUniform1f(noise_cells_per_m, 1.0f / d.texture_cell_m);
      glUniform1ui(object_id, d.object_id);
      glUniform1i(smooth_normals, d.smooth_shading ? 1 : 0);
      glUniform1f(specular, d.material.specular);
      glUniform1f(shininess, ShininessFromRoughness(d.material.roughness));
      if (o.cull == GL_NONE) {
        glDisable(GL_CULL_FACE);
      } else {
        glEnable(GL_CULL_FACE);
        glCullFace(o.cull);
      }
      glBindVertexArray(o.vao);
      glDrawElements(GL_TRIANGLES, o.index_count, GL_UNSIGNED_INT, nullptr);
    }
    glBindVertexArray(0);
  }

  void ReadBack(const PinholeCamera& camera, RenderedView& view) const {
    // glReadPixels writes rows back to back: a caller's region of interest gets its own memory.
    for (cv::Mat* image : {&view.colour, &view.depth, &view.object_ids}) {
      if (!image->isContinuous()) image->release();
    }
    view.colour.create(height, width, CV_8UC3);
    view.depth.create(height, width, CV_32FC1);
    view.object_ids.create(height, width, CV_16UC1);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, view.colour.data);
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    glReadPixels(0, 0, width, height, GL_RED_INTEGER, GL_UNSIGNED_SHORT, view.object_ids.data);
    glReadPixels(0, 0, width, height, GL_DEPTH_COMPONENT, GL_FLOAT, view.depth.data);
    // Invert d = f/(f−n)·(1 − n/z): z = f·n / (f − d·(f − n)); the cleared value d = 1 (nothing
    // drawn: the depth test is "less") becomes 0.
    const double n = camera.near_m, f = camera.far_m;
    float* depth = view.depth.ptr<float>();
    for (std::size_t i = 0, count = view.depth.total(); i < count; ++i) {
      const double d = depth[i];
      depth[i] = d >= 1.0 ? 0.0f : static_cast<float>(f * n / (f - d * (f - n)));
    }
  }
};

OffscreenRenderer::OffscreenRenderer(int width, int height) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384) {
    throw std::invalid_argument("OffscreenRenderer: image size must lie in [1, 16384] per side, got " +
                                std::to_string(width) + "x" + std::to_string(height));
  }
  impl_ = std::make_unique<Impl>(width, height);
}

OffscreenRenderer::~OffscreenRenderer() = default;
OffscreenRenderer::OffscreenRenderer(OffscreenRenderer&&) noexcept = default;
OffscreenRenderer& OffscreenRenderer::operator=(OffscreenRenderer&&) noexcept = default;

int OffscreenRenderer::width() const { return impl_->width; }
int OffscreenRenderer::height() const { return impl_->height; }
const std::string& OffscreenRenderer::gl_renderer() const { return impl_->context.renderer(); }

void OffscreenRenderer::SetObjects(std::vector<RenderObject> objects) {
  ValidateObjects(objects);
  impl_->context.MakeCurrent();
  std::vector<Impl::SceneObject> uploaded;
  uploaded.reserve(objects.size());
  try {
    for (RenderObject& o : objects) uploaded.push_back(Impl::Upload(std::move(o)));
    ThrowOnGlError("OffscreenRenderer::SetObjects");
  } catch (...) {
    for (Impl::SceneObject& o : uploaded) Impl::Free(o);
    throw;
  }
  for (Impl::SceneObject& o : impl_->objects) Impl::Free(o);
  impl_->objects = std::move(uploaded);
}

void OffscreenRenderer::SetObjectPose(std::uint16_t object_id, const Pose& X_WO) {
  if (!X_WO.matrix().allFinite()) {
    throw std::invalid_argument("OffscreenRenderer::SetObjectPose: X_WO of object id " + std::to_string(object_id) +
                                " is not finite");
  }
  for (Impl::SceneObject& o : impl_->objects) {
    if (o.description.object_id == object_id) {
      o.description.X_WO = X_WO;
      return;
    }
  }
  throw std::invalid_argument("OffscreenRenderer::SetObjectPose: no object has id " + std::to_string(object_id));
}

RenderedView OffscreenRenderer::Render(const PinholeCamera& camera, const LightConfig& light) {
  RenderedView view;
  RenderInto(camera, light, view);
  return view;
}

void OffscreenRenderer::RenderInto(const PinholeCamera& camera, const LightConfig& light, RenderedView& view) {
  camera.Validate();
  const CameraIntrinsics& k = camera.intrinsics;
  if (k.width != impl_->width || k.height != impl_->height) {
    throw std::invalid_argument("OffscreenRenderer::Render: camera image is " + std::to_string(k.width) + "x" +
                                std::to_string(k.height) + " but the renderer is " + std::to_string(impl_->width) +
                                "x" + std::to_string(impl_->height));
  }
  light.Validate();
  impl_->context.MakeCurrent();
  impl_->Draw(camera, light);
  impl_->ReadBack(camera, view);
  ThrowOnGlError("OffscreenRenderer::Render");
  AddSensorNoise(light, view.colour);
}

}  // namespace hapnav::perception
