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

// One GL call sequence at a time, process-wide. Held exclusively while a context is made or
// destroyed (GlContext::Create and the destructors take it themselves), while a renderer sets up
// or tears down its shaders, meshes and textures, and while it draws and reads back (Render,
// RenderGeometry). Each skier's thread makes its own contexts (the render's, the tracker's).
// Mesa 22's llvmpipe has had sporadic crashes with contexts on many threads: first with contexts
// made and torn down at once (reported by other projects' CI), and on 2026-12-25, with drawing
// still shared, a SIGSEGV inside swrast_dri under Renderer::Draw from the tracker's visibility
// render in a 2-job `run` (CI, long/paper_20s; likely the same once locally in knobs/symmetry),
// not reproduced in 10 reruns. So drawing is serialised too: the solves stay parallel.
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
