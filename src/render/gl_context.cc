// EGL display + OpenGL 3.3+ core context without any window system (headless servers and CI).
//
// GL entry points: the library links GLVND's libOpenGL and uses the core prototypes from
// <GL/glcorearb.h> (GL_GLEXT_PROTOTYPES). libOpenGL exports every core function up to 4.6 and
// dispatches each call to the vendor library (Mesa or NVIDIA) that owns the current EGL
// context, so no loader or function-pointer table is needed. Only EGL extension functions come
// from eglGetProcAddress.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
#include <dlfcn.h>
#include <link.h>
#include <malloc.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "core/diagnostics.h"
#include "render/renderer.h"

namespace formsim::render {

namespace {

// llvmpipe allocates and frees many large blocks per frame (scene bins, tile buffers). With
// glibc's default thresholds each of them is a fresh mmap/munmap plus page faults, which made
// frames up to 3.6x slower in a VM; raising the thresholds keeps those
// blocks in the heap and gives identical images. Done once per process, unless the user set
// MALLOC_MMAP_THRESHOLD_ / MALLOC_TRIM_THRESHOLD_ in the environment (glibc then obeys those).
void tune_malloc_for_llvmpipe() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!std::getenv("MALLOC_MMAP_THRESHOLD_"))
      mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);  // glibc's maximum on 64-bit
    if (!std::getenv("MALLOC_TRIM_THRESHOLD_")) mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  });
}

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    const bool starts = p == list || p[-1] == ' ';
    const bool ends = p[n] == ' ' || p[n] == '\0';
    if (starts && ends) return true;
  }
  return false;
}

std::string egl_error_string(EGLint e) {
  switch (e) {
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
      char buf[32];
      std::snprintf(buf, sizeof buf, "EGL error 0x%04x", static_cast<unsigned>(e));
      return buf;
    }
  }
}

std::string last_egl_error() { return egl_error_string(eglGetError()); }

template <typename F>
F egl_proc(const char* name) {
  return reinterpret_cast<F>(eglGetProcAddress(name));
}

#if defined(__SANITIZE_ADDRESS__)
#define FORMSIM_PIN_GL_LIBRARIES 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FORMSIM_PIN_GL_LIBRARIES 1
#endif
#endif

#ifdef FORMSIM_PIN_GL_LIBRARIES
// ASan builds only. LeakSanitizer finds live blocks by scanning the globals of the libraries
// still mapped at exit; Mesa unloads its DRI driver at eglTerminate, after which the blocks
// that only the driver's globals point to read as leaked (two 56-byte callocs, unsymbolised).
// Marking every library loaded so far as RTLD_NODELETE keeps them mapped, and scanned.
void pin_loaded_libraries() {
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void*) {
        if (info->dlpi_name && info->dlpi_name[0] != '\0')
          dlopen(info->dlpi_name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);  // handle not kept
        return 0;
      },
      nullptr);
}
#endif

// EGL displays are per-process singletons: two GlContexts on the same platform share one
// EGLDisplay, and eglTerminate would pull it from under the other. Count users per display.
std::mutex g_display_mutex;
std::map<EGLDisplay, int> g_display_users;

bool acquire_display(EGLDisplay d) {
  std::lock_guard<std::mutex> lock(g_display_mutex);
  int& users = g_display_users[d];
  if (users == 0) {
    EGLint major = 0, minor = 0;
    if (!eglInitialize(d, &major, &minor)) {
      g_display_users.erase(d);
      return false;
    }
#ifdef FORMSIM_PIN_GL_LIBRARIES
    pin_loaded_libraries();
#endif
  }
  ++users;
  return true;
}

void release_display(EGLDisplay d) {
  std::lock_guard<std::mutex> lock(g_display_mutex);
  auto it = g_display_users.find(d);
  if (it == g_display_users.end()) return;
  if (--it->second == 0) {
    eglTerminate(d);
    g_display_users.erase(it);
  }
}

struct DeviceCandidate {
  EGLDeviceEXT device;
  int index;
  int rank;  // 0 NVIDIA, 1 other hardware, 2 Mesa's software device
};

std::vector<DeviceCandidate> enumerate_devices() {
  std::vector<DeviceCandidate> out;
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!has_extension(client, "EGL_EXT_device_enumeration") &&
      !has_extension(client, "EGL_EXT_device_base"))
    return out;
  auto query_devices = egl_proc<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
  auto query_string = egl_proc<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
  if (!query_devices) return out;
  EGLint n = 0;
  if (!query_devices(0, nullptr, &n) || n <= 0) return out;
  std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(n));
  if (!query_devices(n, devices.data(), &n)) return out;
  for (EGLint i = 0; i < n; ++i) {
    const char* ext = query_string ? query_string(devices[i], EGL_EXTENSIONS) : nullptr;
    int rank = 1;
    if (has_extension(ext, "EGL_MESA_device_software"))
      rank = 2;
    else if (has_extension(ext, "EGL_NV_device_cuda"))
      rank = 0;
    out.push_back({devices[i], i, rank});
  }
  std::stable_sort(out.begin(), out.end(), [](const DeviceCandidate& a, const DeviceCandidate& b) {
    return a.rank < b.rank;
  });
  return out;
}

}  // namespace

struct GlContext::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  GlInfo info;
};

GlContext::GlContext() : impl_(std::make_unique<Impl>()) {}

GlContext::~GlContext() {
  if (!impl_ || impl_->display == EGL_NO_DISPLAY) return;
  if (eglGetCurrentContext() == impl_->context)
    eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (impl_->context != EGL_NO_CONTEXT) eglDestroyContext(impl_->display, impl_->context);
  release_display(impl_->display);
}

const GlInfo& GlContext::info() const { return impl_->info; }

void GlContext::make_current() {
  if (!eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context))
    throw Error("EGL: eglMakeCurrent failed: " + last_egl_error());
}

namespace {

// Initialises `d`, makes a 3.3+ core context current on it. On failure returns false with the
// reason in `why` and leaves nothing behind.
bool open_context(EGLDisplay d, EGLContext& ctx_out, std::string& why) {
  if (d == EGL_NO_DISPLAY) {
    why = "no EGL display (" + last_egl_error() + ")";
    return false;
  }
  if (!acquire_display(d)) {
    why = "eglInitialize failed (" + last_egl_error() + ")";
    return false;
  }
  const char* ext = eglQueryString(d, EGL_EXTENSIONS);
  if (!has_extension(ext, "EGL_KHR_no_config_context") &&
      !has_extension(ext, "EGL_MESA_configless_context")) {
    why = "display lacks EGL_KHR_no_config_context";
    release_display(d);
    return false;
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    why = "eglBindAPI(EGL_OPENGL_API) failed (" + last_egl_error() + ")";
    release_display(d);
    return false;
  }
  const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                            3,
                            EGL_CONTEXT_MINOR_VERSION,
                            3,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK,
                            EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                            EGL_NONE};
  EGLContext ctx = eglCreateContext(d, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
  if (ctx == EGL_NO_CONTEXT) {
    why = "eglCreateContext(3.3 core) failed (" + last_egl_error() + ")";
    release_display(d);
    return false;
  }
  if (!eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
    why = "eglMakeCurrent without surface failed (" + last_egl_error() + ")";
    eglDestroyContext(d, ctx);
    release_display(d);
    return false;
  }
  ctx_out = ctx;
  return true;
}

std::string gl_string(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "";
}

bool try_surfaceless(EGLDisplay& d, EGLContext& ctx, std::string& why) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!has_extension(client, "EGL_MESA_platform_surfaceless")) {
    why = "EGL_MESA_platform_surfaceless is not available";
    return false;
  }
  auto get_display = egl_proc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
  if (!get_display) {
    why = "eglGetPlatformDisplayEXT is not available";
    return false;
  }
  d = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  return open_context(d, ctx, why);
}

// FORMSIM_EGL_DEVICE=N restricts the device platform to EGL device N (eglQueryDevicesEXT order).
bool try_device(EGLDisplay& d, EGLContext& ctx, std::string& why) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!has_extension(client, "EGL_EXT_platform_device")) {
    why = "EGL_EXT_platform_device is not available";
    return false;
  }
  auto get_display = egl_proc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
  if (!get_display) {
    why = "eglGetPlatformDisplayEXT is not available";
    return false;
  }
  auto devices = enumerate_devices();
  if (const char* want = std::getenv("FORMSIM_EGL_DEVICE")) {
    const int index = std::atoi(want);
    std::erase_if(devices, [&](const DeviceCandidate& c) { return c.index != index; });
    if (devices.empty()) {
      why = std::string("FORMSIM_EGL_DEVICE=") + want + " names no EGL device";
      return false;
    }
  }
  if (devices.empty()) {
    why = "no EGL device found (eglQueryDevicesEXT)";
    return false;
  }
  std::string reasons;
  for (const DeviceCandidate& c : devices) {
    std::string r;
    d = get_display(EGL_PLATFORM_DEVICE_EXT, c.device, nullptr);
    if (open_context(d, ctx, r)) return true;
    reasons +=
        (reasons.empty() ? "" : "; ") + std::string("device ") + std::to_string(c.index) + ": " + r;
  }
  why = reasons;
  return false;
}

}  // namespace

std::unique_ptr<GlContext> GlContext::create(EglPlatform platform) {
  tune_malloc_for_llvmpipe();

  if (platform == EglPlatform::automatic) {
    if (const char* env = std::getenv("FORMSIM_EGL_PLATFORM")) {
      const std::string v = env;
      if (v == "surfaceless")
        platform = EglPlatform::surfaceless;
      else if (v == "device")
        platform = EglPlatform::device;
      else if (!v.empty() && v != "auto" && v != "automatic")
        throw Error("FORMSIM_EGL_PLATFORM='" + v + "': expected surfaceless, device or auto");
    }
  }

  EGLDisplay d = EGL_NO_DISPLAY;
  EGLContext ctx = EGL_NO_CONTEXT;
  std::string why;
  std::string used;
  switch (platform) {
    case EglPlatform::surfaceless:
      if (!try_surfaceless(d, ctx, why)) throw Error("EGL surfaceless platform: " + why);
      used = "surfaceless";
      break;
    case EglPlatform::device:
      if (!try_device(d, ctx, why)) throw Error("EGL device platform: " + why);
      used = "device";
      break;
    case EglPlatform::automatic: {
      // A GPU (anything but Mesa's software device) goes first; llvmpipe through surfaceless
      // otherwise or when the device path fails.
      bool hardware = false;
      for (const auto& c : enumerate_devices()) hardware = hardware || c.rank < 2;
      std::string why_device;
      if (hardware && try_device(d, ctx, why_device)) {
        used = "device";
      } else if (try_surfaceless(d, ctx, why)) {
        used = "surfaceless";
      } else {
        throw Error("EGL: no usable platform (surfaceless: " + why +
                    (hardware ? "; device: " + why_device : std::string()) + ")");
      }
      break;
    }
  }

  std::unique_ptr<GlContext> out(new GlContext());
  out->impl_->display = d;
  out->impl_->context = ctx;
  GlInfo& info = out->impl_->info;
  info.platform = used;
  info.vendor = gl_string(GL_VENDOR);
  info.renderer = gl_string(GL_RENDERER);
  info.version = gl_string(GL_VERSION);
  glGetIntegerv(GL_MAJOR_VERSION, &info.version_major);
  glGetIntegerv(GL_MINOR_VERSION, &info.version_minor);
  if (info.version_major * 10 + info.version_minor < 33)
    throw Error("EGL " + used + ": got OpenGL " + info.version + ", need 3.3 core or newer");
  return out;
}

}  // namespace formsim::render
