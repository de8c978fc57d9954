#include "engine/render/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <vector>

#include "engine/render/gl.h"

namespace pushtamp::render {

namespace {

std::string EglErrorName(EGLint code) {
  switch (code) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    default: {
      char buf[32];
      std::snprintf(buf, sizeof buf, "egl error 0x%x", static_cast<unsigned>(code));
      return buf;
    }
  }
}

bool HasExtension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

struct Opened {
  EGLDisplay display = EGL_NO_DISPLAY;
  std::string vendor;
};

// a display on mesa's surfaceless platform
Opened OpenSurfaceless(std::string* why) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!HasExtension(client, "EGL_MESA_platform_surfaceless")) {
    *why = "EGL_MESA_platform_surfaceless not offered by any egl vendor";
    return {};
  }
  auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_display) {
    *why = "eglGetPlatformDisplayEXT missing";
    return {};
  }
  EGLDisplay display = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) {
    *why = "eglGetPlatformDisplayEXT(surfaceless) failed: " + EglErrorName(eglGetError());
    return {};
  }
  return {display, ""};
}

// a display on an enumerated egl device; hardware devices are preferred over mesa's software one
Opened OpenDevice(int device_index, bool hardware_only, std::string* why) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!HasExtension(client, "EGL_EXT_platform_device") ||
      !HasExtension(client, "EGL_EXT_device_enumeration")) {
    *why = "EGL_EXT_platform_device / EGL_EXT_device_enumeration not offered";
    return {};
  }
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto query_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      eglGetProcAddress("eglQueryDeviceStringEXT"));
  auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!query_devices || !query_string || !get_display) {
    *why = "egl device functions missing";
    return {};
  }
  EGLint count = 0;
  if (!query_devices(0, nullptr, &count) || count <= 0) {
    *why = "no egl devices";
    return {};
  }
  std::vector<EGLDeviceEXT> devices(count);
  query_devices(count, devices.data(), &count);
  std::vector<int> order;
  if (device_index >= 0) {
    if (device_index >= count) {
      *why = "device index " + std::to_string(device_index) + " but only " + std::to_string(count) +
             " egl devices";
      return {};
    }
    order.push_back(device_index);
  } else {
    for (int i = 0; i < count; ++i) {
      const char* ext = query_string(devices[i], EGL_EXTENSIONS);
      const bool software = HasExtension(ext, "EGL_MESA_device_software");
      if (!(hardware_only && software)) order.push_back(i);
    }
    if (order.empty()) {
      *why = std::to_string(count) + " egl device(s), none of them hardware";
      return {};
    }
  }
  for (int i : order) {
    EGLDisplay display = get_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
    if (display != EGL_NO_DISPLAY) return {display, std::to_string(i)};
  }
  *why = "eglGetPlatformDisplayEXT(device) failed: " + EglErrorName(eglGetError());
  return {};
}

}  // namespace

EglPlatform ParseEglPlatform(const std::string& word) {
  if (word == "auto" || word.empty()) return EglPlatform::kAuto;
  if (word == "device") return EglPlatform::kDevice;
  if (word == "surfaceless") return EglPlatform::kSurfaceless;
  throw Error("unknown egl platform '" + word + "' (expected auto, device or surfaceless)");
}

namespace {

// egl displays are per-platform singletons that several contexts share, and eglTerminate ends
// every context on one: count the users and terminate with the last
std::mutex& DisplayMutex() {
  static std::mutex m;
  return m;
}

std::map<EGLDisplay, int>& DisplayUsers() {
  static std::map<EGLDisplay, int> users;
  return users;
}

bool InitializeDisplay(EGLDisplay display, EGLint* major, EGLint* minor) {
  std::lock_guard<std::mutex> lock(DisplayMutex());
  if (!eglInitialize(display, major, minor)) return false;
  ++DisplayUsers()[display];
  return true;
}

void ReleaseDisplay(EGLDisplay display) {
  std::lock_guard<std::mutex> lock(DisplayMutex());
  auto it = DisplayUsers().find(display);
  if (it == DisplayUsers().end()) return;
  if (--it->second > 0) return;
  DisplayUsers().erase(it);
  eglTerminate(display);
}

}  // namespace

std::unique_ptr<EglContext> EglContext::Create(const EglOptions& options) {
  EglPlatform platform = options.platform;
  if (platform == EglPlatform::kAuto) {
    if (const char* env = std::getenv("PUSHTAMP_EGL_PLATFORM"); env && *env) {
      platform = ParseEglPlatform(env);
    }
  }

  // the platforms to try, in order
  struct Try {
    std::string name;
    bool device;
    bool hardware_only;
  };
  std::vector<Try> tries;
  if (platform == EglPlatform::kDevice) tries.push_back({"device", true, false});
  if (platform == EglPlatform::kAuto) tries.push_back({"device", true, true});
  if (platform != EglPlatform::kDevice) tries.push_back({"surfaceless", false, false});

  std::string failures;
  for (const Try& t : tries) {
    std::string why;
    Opened opened = t.device ? OpenDevice(options.device_index, t.hardware_only, &why)
                             : OpenSurfaceless(&why);
    auto fail = [&](const std::string& reason) {
      failures += (failures.empty() ? "" : "; ") + t.name + ": " + reason;
    };
    if (opened.display == EGL_NO_DISPLAY) {
      fail(why);
      continue;
    }
    EGLint major = 0, minor = 0;
    if (!InitializeDisplay(opened.display, &major, &minor)) {
      fail("eglInitialize failed: " + EglErrorName(eglGetError()));
      continue;
    }
    // from here on a failure must release the display it initialised
    auto fail_terminate = [&](const std::string& reason) {
      fail(reason);
      ReleaseDisplay(opened.display);
    };
    if (!eglBindAPI(EGL_OPENGL_API)) {
      fail_terminate("eglBindAPI(EGL_OPENGL_API) failed: " + EglErrorName(eglGetError()));
      continue;
    }
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                                     EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                     EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8,
                                     EGL_NONE};
    EGLConfig config = nullptr;
    EGLint num_configs = 0;
    if (!eglChooseConfig(opened.display, config_attribs, &config, 1, &num_configs) ||
        num_configs < 1) {
      fail_terminate("no pbuffer-capable opengl egl config");
      continue;
    }
    const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3,
                                      EGL_CONTEXT_MINOR_VERSION, 3,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                      EGL_NONE};
    EGLContext context = eglCreateContext(opened.display, config, EGL_NO_CONTEXT, context_attribs);
    if (context == EGL_NO_CONTEXT) {
      fail_terminate("eglCreateContext(opengl 3.3 core) failed: " + EglErrorName(eglGetError()));
      continue;
    }
    const EGLint pbuffer_attribs[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
    EGLSurface surface = eglCreatePbufferSurface(opened.display, config, pbuffer_attribs);
    // surfaceless contexts are fine too: all drawing goes to framebuffer objects
    if (!eglMakeCurrent(opened.display, surface, surface, context)) {
      const std::string err = EglErrorName(eglGetError());
      if (surface != EGL_NO_SURFACE) eglDestroySurface(opened.display, surface);
      eglDestroyContext(opened.display, context);
      fail_terminate("eglMakeCurrent failed: " + err);
      continue;
    }
    const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    if (!version) {
      eglMakeCurrent(opened.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      if (surface != EGL_NO_SURFACE) eglDestroySurface(opened.display, surface);
      eglDestroyContext(opened.display, context);
      fail_terminate("context made current but glGetString(GL_VERSION) is null");
      continue;
    }
    auto result = std::unique_ptr<EglContext>(new EglContext());
    result->display_ = opened.display;
    result->context_ = context;
    result->surface_ = surface;
    result->platform_ = t.name;
    result->renderer_ = renderer ? renderer : "?";
    const char* vendor = eglQueryString(opened.display, EGL_VENDOR);
    result->description_ = "egl " + t.name + (opened.vendor.empty() ? "" : " " + opened.vendor) +
                           " (" + (vendor ? vendor : "?") + "): " + version + ", " +
                           result->renderer_;
    return result;
  }
  throw NoGlContextError(
      "no opengl 3.3 context available (tried egl " + failures +
      "). install mesa's egl (libegl-mesa0, libgl1-mesa-dri) or a gpu driver with egl; "
      "PUSHTAMP_EGL_PLATFORM=surfaceless forces mesa's software path");
}

EglContext::~EglContext() {
  EGLDisplay display = static_cast<EGLDisplay>(display_);
  if (display == EGL_NO_DISPLAY) return;
  if (eglGetCurrentContext() == static_cast<EGLContext>(context_)) {
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  if (surface_) eglDestroySurface(display, static_cast<EGLSurface>(surface_));
  if (context_) eglDestroyContext(display, static_cast<EGLContext>(context_));
  ReleaseDisplay(display);
}

void EglContext::MakeCurrent() {
  EGLSurface surface = surface_ ? static_cast<EGLSurface>(surface_) : EGL_NO_SURFACE;
  if (!eglMakeCurrent(static_cast<EGLDisplay>(display_), surface, surface,
                      static_cast<EGLContext>(context_))) {
    throw NoGlContextError("eglMakeCurrent failed: " + EglErrorName(eglGetError()));
  }
}

void EglContext::ReleaseCurrent() {
  eglMakeCurrent(static_cast<EGLDisplay>(display_), EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
}

}  // namespace pushtamp::render
