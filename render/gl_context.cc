#include "render/gl_context.h"

#define EGL_EGLEXT_PROTOTYPES
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/osmesa.h>

#include <cstdlib>
#include <vector>

#include "common/error.h"

namespace skiskill {
namespace {

template <typename GetProc>
void LoadFunctions(GetProc get_proc, const std::string& backend, GlFunctions* gl) {
#define SKISKILL_GL_LOAD(type, name)                       \
  gl->name = reinterpret_cast<type>(get_proc("gl" #name)); \
  if (gl->name == nullptr) throw RunError(backend + ": OpenGL function gl" #name " is missing");
  SKISKILL_GL_FUNCTIONS(SKISKILL_GL_LOAD)
#undef SKISKILL_GL_LOAD
}

class OsMesaContext final : public GlContext {
 public:
  OsMesaContext() {
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              24,
                              OSMESA_STENCIL_BITS,
                              0,
                              OSMESA_ACCUM_BITS,
                              0,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              3,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              3,
                              0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (context_ == nullptr) throw RunError("osmesa: cannot create an OpenGL 3.3 core context");
    MakeCurrent();
    LoadFunctions(
        [](const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); },
        "osmesa", &gl_);
  }
  ~OsMesaContext() override {
    std::unique_lock<std::shared_mutex> lock(GlLifetimeMutex());
    // Unbind first: destroying the current context leaves Mesa's per-thread state pointing at it
    // (LeakSanitizer reports what OSMesaMakeCurrent allocated).
    if (OSMesaGetCurrentContext() == context_) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(context_);
  }
  void MakeCurrent() override {
    // The default framebuffer is never drawn to (the renderer uses its own FBO), so it is tiny.
    if (!OSMesaMakeCurrent(context_, buffer_, GL_UNSIGNED_BYTE, 4, 4)) {
      throw RunError("osmesa: cannot make the context current");
    }
  }
  GlBackend backend() const override { return GlBackend::kOsMesa; }

 private:
  OSMesaContext context_ = nullptr;
  unsigned char buffer_[4 * 4 * 4] = {};
};

class EglContext final : public GlContext {
 public:
  EglContext() {
    display_ = OpenDisplay();
    EGLint major = 0, minor = 0;
    if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, &major, &minor)) {
      throw RunError("egl: no display on the surfaceless or device platform");
    }
    if (!eglBindAPI(EGL_OPENGL_API)) throw RunError("egl: the OpenGL API is not supported");
    const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE,
                                        EGL_PBUFFER_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!eglChooseConfig(display_, config_attributes, &config, 1, &count) || count == 0) {
      config = nullptr;  // EGL_KHR_no_config_context: surfaceless platforms may offer no config
    }
    const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                         3,
                                         EGL_CONTEXT_MINOR_VERSION,
                                         3,
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                         EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                         EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attributes);
    if (context_ == EGL_NO_CONTEXT) throw RunError("egl: cannot create an OpenGL 3.3 core context");
    MakeCurrent();
    LoadFunctions([](const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); },
                  "egl", &gl_);
  }
  ~EglContext() override {
    std::unique_lock<std::shared_mutex> lock(GlLifetimeMutex());
    // Unbind first (only if it is this one: another context may be current on this thread).
    if (eglGetCurrentContext() == context_)
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    // The display is shared by every context of the process (EGL reference semantics); it is
    // left initialised rather than torn down under another live context.
  }
  void MakeCurrent() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      throw RunError("egl: cannot make the context current without a surface");
    }
  }
  GlBackend backend() const override { return GlBackend::kEgl; }

 private:
  static EGLDisplay OpenDisplay() {
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (get_platform_display == nullptr) return EGL_NO_DISPLAY;
    EGLDisplay display =
        get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (display != EGL_NO_DISPLAY && eglInitialize(display, &major, &minor)) return display;
    // GPU drivers without Mesa's surfaceless platform (NVIDIA): the first EGL device.
    auto query_devices =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    if (query_devices == nullptr) return EGL_NO_DISPLAY;
    EGLDeviceEXT devices[8];
    EGLint num_devices = 0;
    if (!query_devices(8, devices, &num_devices) || num_devices == 0) return EGL_NO_DISPLAY;
    return get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[0], nullptr);
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace

std::string_view GlBackendName(GlBackend backend) {
  return backend == GlBackend::kEgl ? "egl" : "osmesa";
}

GlBackend ParseGlBackend(std::string_view name) {
  if (name == "egl") return GlBackend::kEgl;
  if (name == "osmesa") return GlBackend::kOsMesa;
  throw InputError("", "field backend",
                   "expected 'egl' or 'osmesa', found '" + std::string(name) + "'");
}

GlBackend DefaultGlBackend() {
  const char* value = std::getenv("SKISKILL_GL_BACKEND");
  if (value == nullptr || *value == '\0') return GlBackend::kEgl;
  const std::string_view name(value);
  if (name == "egl") return GlBackend::kEgl;
  if (name == "osmesa") return GlBackend::kOsMesa;
  throw InputError("", "environment variable SKISKILL_GL_BACKEND",
                   "expected 'egl' or 'osmesa', found '" + std::string(name) + "'");
}

std::shared_mutex& GlLifetimeMutex() {
  static std::shared_mutex mutex;
  return mutex;
}

std::string GlContext::Description() const {
  auto text = [&](GLenum name) {
    const GLubyte* value = gl_.GetString(name);
    return value ? std::string(reinterpret_cast<const char*>(value)) : std::string("?");
  };
  return text(GL_RENDERER) + " / " + text(GL_VERSION);
}

std::unique_ptr<GlContext> GlContext::Create(GlBackend backend) {
  std::unique_lock<std::shared_mutex> lock(GlLifetimeMutex());
  if (backend == GlBackend::kOsMesa) return std::make_unique<OsMesaContext>();
  return std::make_unique<EglContext>();
}

}  // namespace skiskill

// Mesa's OSMesaDestroyContext (through Mesa 23 at least) frees neither the osmesa_buffer that
// OSMesaMakeCurrent attached to the context nor a small per-context record made by
// OSMesaCreateContextAttribs: 480 bytes for the first context of a process, 184 for each further
// one, whether or not the context was unbound first (measured with a bare C program on Debian 12's
// Mesa 22.3). No public call frees them, so LeakSanitizer is told to expect leaks whose allocation
// stack runs through libOSMesa. Our own objects (a GlContext never destroyed) are allocated from
// our frames and are still reported. Only read by binaries linked with a sanitizer.
extern "C" __attribute__((visibility("default"), used)) const char* __lsan_default_suppressions() {
  return "leak:libOSMesa.so\n";
}
