// One small interface over an off-screen OpenGL 3.3 core context. Two backends: OSMesa (Mesa's
// software rasteriser, removed from Mesa 25.1) and EGL on the surfaceless platform (software or
// GPU; the future). The renderer draws into its own framebuffer object, so a context needs no
// window or surface of its own.
#pragma once

#include <memory>
#include <mutex>
#include <shared_mutex>
#include <string>
#include <string_view>

#include "render/gl_functions.h"

namespace skiskill {

enum class GlBackend { kEgl, kOsMesa };

// "egl" or "osmesa".
std::string_view GlBackendName(GlBackend backend);
// Parses a backend name; throws InputError (field "backend") for anything else.
GlBackend ParseGlBackend(std::string_view name);
// The default: EGL, the path that outlives OSMesa. SKISKILL_GL_BACKEND=osmesa overrides it; any
// other non-empty value throws InputError naming the variable. Options structs call this in their
// default member initialisers, so the CLI builds them inside its try (tools/main.cc: exit 2).
GlBackend DefaultGlBackend();

// Between the driver's bookkeeping and its drawing. Held exclusively while a context is made or
// destroyed (GlContext::Create and the destructors take it themselves) and while a renderer sets
// up or tears down its shaders, meshes and textures; held shared while a renderer draws and reads
// back. So contexts are made and torn down one at a time, never while another thread draws, and
// drawing stays parallel. Each skier's thread makes its own contexts (the render's, the
// tracker's), and Mesa 22's llvmpipe has had sporadic crashes from contexts made and torn down on
// many threads at once (reported by other projects' CI; a crash of unknown cause in this
// project's CI, never reproduced here, led to this lock).
std::shared_mutex& GlLifetimeMutex();

class GlContext {
 public:
  // Each backend unbinds its context (if current on this thread) before destroying it.
  virtual ~GlContext() = default;
  // Makes the context current on the calling thread.
  virtual void MakeCurrent() = 0;
  virtual GlBackend backend() const = 0;
  const GlFunctions& gl() const { return gl_; }
  // GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits) / 3.3 (Core Profile) ...".
  std::string Description() const;

  // Creates and makes current a context of the given backend. Throws RunError (exit status 1)
  // naming the backend and why when none can be made.
  static std::unique_ptr<GlContext> Create(GlBackend backend);

 protected:
  GlFunctions gl_;
};

}  // namespace skiskill
