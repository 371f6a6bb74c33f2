#pragma once
// A headless OpenGL context through EGL (docs/design.md §8, §12 "Offscreen OpenGL"): no display, no window,
// no GPU needed. Mesa's surfaceless platform (EGL_MESA_platform_surfaceless) is tried first — on a
// machine without a GPU it gives llvmpipe, a software rasteriser; the EGL device platform
// (EGL_EXT_platform_device, e.g. an NVIDIA driver) serves when surfaceless is unavailable.

#include <string>

namespace hapnav::perception {

/// Owns an EGL display and a desktop OpenGL ≥ 3.3 core-profile context without any surface (draw
/// into framebuffer objects), made current on the constructing thread.
///
/// Not copyable or movable. A context is current on at most one thread at a time: use one
/// EglContext from one thread, or call MakeCurrent after the previous thread let go of it. Several
/// EglContexts may live in one process. They share one EGL display, initialised by the first and
/// kept until the process exits (terminating it would unload the driver for the next context).
class EglContext {
 public:
  /// Creates and makes current the context. Throws std::runtime_error naming the step that failed
  /// — no EGL platform or display, eglInitialize, no OpenGL config, eglBindAPI, context creation,
  /// eglMakeCurrent, or an OpenGL version below 3.3 — with the EGL error code and a hint (on
  /// Debian: install libegl-mesa0 libgl1-mesa-dri).
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  /// Makes this context current on the calling thread (cheap when it already is). Throws
  /// std::runtime_error when EGL refuses, e.g. because another thread holds it.
  void MakeCurrent() const;

  /// GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  const std::string& renderer() const { return renderer_; }
  /// GL_VENDOR, e.g. "Mesa".
  const std::string& vendor() const { return vendor_; }
  /// GL_VERSION, e.g. "4.5 (Core Profile) Mesa 22.3.6".
  const std::string& version() const { return version_; }
  /// The EGL platform in use: "surfaceless" or "device".
  const std::string& platform() const { return platform_; }

 private:
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  std::string renderer_, vendor_, version_, platform_;
};

}  // namespace hapnav::perception
