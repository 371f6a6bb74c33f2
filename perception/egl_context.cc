#include "perception/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace hapnav::perception {
namespace {

constexpr std::string_view kHint =
    " (hint: headless OpenGL needs Mesa's EGL platform and drivers; on Debian install libegl-mesa0 "
    "libgl1-mesa-dri)";

[[noreturn]] void Fail(const std::string& what) {
  throw std::runtime_error("EglContext: " + what + std::string(kHint));
}

std::string EglErrorName(EGLint code) {
  switch (code) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    default: {
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "EGL error 0x%04x", static_cast<unsigned>(code));
      return buffer;
    }
  }
}

std::string LastEglError() { return EglErrorName(eglGetError()); }

bool HasExtension(const char* list, std::string_view name) {
  if (list == nullptr) return false;
  std::string_view rest(list);
  while (!rest.empty()) {
    const std::size_t end = rest.find(' ');
    if (rest.substr(0, end) == name) return true;
    if (end == std::string_view::npos) break;
    rest.remove_prefix(end + 1);
  }
  return false;
}

// A display, once initialised, is kept for the process (Mesa's exit handler terminates it).
// Mesa hands out one EGLDisplay per platform and native display, shared by every user, and
// terminating it unloads the driver — which a later context would load again, and whose small
// allocations LeakSanitizer then reports from the unloaded module.
bool InitializeDisplay(EGLDisplay display) {
  EGLint major = 0, minor = 0;
  return eglInitialize(display, &major, &minor) == EGL_TRUE;
}

struct OpenedDisplay {
  EGLDisplay display = EGL_NO_DISPLAY;
  std::string platform;
};

// Surfaceless first, then each EGL device; the display returned is initialised.
OpenedDisplay OpenDisplay() {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  const auto get_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!HasExtension(client, "EGL_EXT_platform_base") || get_display == nullptr) {
    Fail("no EGL display: the EGL library offers no EGL_EXT_platform_base (client extensions: \"" +
         std::string(client ? client : "") + "\")");
  }
  std::string tried;
  if (HasExtension(client, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay display = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display != EGL_NO_DISPLAY && InitializeDisplay(display)) return {display, "surfaceless"};
    tried += "surfaceless platform failed (" + LastEglError() + "); ";
  } else {
    tried += "no EGL_MESA_platform_surfaceless; ";
  }
  const auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  if (HasExtension(client, "EGL_EXT_platform_device") && query_devices != nullptr) {
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    if (query_devices(16, devices, &count) != EGL_TRUE) count = 0;
    for (EGLint i = 0; i < count; ++i) {
      EGLDisplay display = get_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
      if (display != EGL_NO_DISPLAY && InitializeDisplay(display)) return {display, "device"};
    }
    tried += "device platform: none of " + std::to_string(count) + " EGL devices initialised";
  } else {
    tried += "no EGL_EXT_platform_device";
  }
  Fail("no EGL display: " + tried);
}

}  // namespace

EglContext::EglContext() {
  OpenedDisplay opened = OpenDisplay();
  display_ = opened.display;
  platform_ = std::move(opened.platform);
  const EGLDisplay display = static_cast<EGLDisplay>(display_);
  try {
    const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
    if (!HasExtension(extensions, "EGL_KHR_surfaceless_context")) {
      Fail("the " + platform_ + " EGL display lacks EGL_KHR_surfaceless_context");
    }
    if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
      Fail("eglBindAPI(EGL_OPENGL_API) failed (" + LastEglError() + "): no desktop OpenGL");
    }
    // Pbuffer-capable configs first (what surfaceless Mesa offers); else any OpenGL config.
    EGLConfig config = nullptr;
    EGLint count = 0;
    for (EGLint surface_type : {EGL_PBUFFER_BIT, 0}) {
      const EGLint attributes[] = {EGL_SURFACE_TYPE,
                                   surface_type,
                                   EGL_RENDERABLE_TYPE,
                                   EGL_OPENGL_BIT,
                                   EGL_RED_SIZE,
                                   8,
                                   EGL_GREEN_SIZE,
                                   8,
                                   EGL_BLUE_SIZE,
                                   8,
                                   EGL_NONE};
      if (eglChooseConfig(display, attributes, &config, 1, &count) == EGL_TRUE && count > 0) break;
    }
    if (count < 1) Fail("no EGL config with OpenGL and 8-bit RGB on the " + platform_ + " display");
    const EGLint context_attributes[] = {
        EGL_CONTEXT_MAJOR_VERSION,           3,       EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
        EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    context_ = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
    if (context_ == EGL_NO_CONTEXT) {
      context_ = nullptr;
      Fail("context creation failed: no OpenGL 3.3 core context (" + LastEglError() + ")");
    }
    if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, static_cast<EGLContext>(context_)) != EGL_TRUE) {
      Fail("eglMakeCurrent of the new context without a surface failed (" + LastEglError() + ")");
    }
    GLint major = 0, minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    const auto text = [](GLenum name) {
      const GLubyte* s = glGetString(name);
      return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();
    };
    renderer_ = text(GL_RENDERER);
    vendor_ = text(GL_VENDOR);
    version_ = text(GL_VERSION);
    if (major * 10 + minor < 33) {
      Fail("context creation gave OpenGL " + std::to_string(major) + "." + std::to_string(minor) + " (" + version_ +
           "), need 3.3 core");
    }
  } catch (...) {
    if (context_ != nullptr) {
      if (eglGetCurrentContext() == context_) {
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      }
      eglDestroyContext(display, static_cast<EGLContext>(context_));
    }
    throw;
  }
}

EglContext::~EglContext() {
  const EGLDisplay display = static_cast<EGLDisplay>(display_);
  if (eglGetCurrentContext() == context_) {
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  eglDestroyContext(display, static_cast<EGLContext>(context_));
}

void EglContext::MakeCurrent() const {
  if (eglGetCurrentContext() == context_) return;
  if (eglQueryAPI() != EGL_OPENGL_API && eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
    throw std::runtime_error("EglContext::MakeCurrent: eglBindAPI(EGL_OPENGL_API) failed (" + LastEglError() + ")");
  }
  if (eglMakeCurrent(static_cast<EGLDisplay>(display_), EGL_NO_SURFACE, EGL_NO_SURFACE,
                     static_cast<EGLContext>(context_)) != EGL_TRUE) {
    throw std::runtime_error("EglContext::MakeCurrent: eglMakeCurrent failed (" + LastEglError() +
                             "); is the context current on another thread?");
  }
}

}  // namespace hapnav::perception
