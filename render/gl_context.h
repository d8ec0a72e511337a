#pragma once
// The OpenGL context the rasteriser draws in, behind one interface: Mesa's OSMesa (removed
// from Mesa in 25.1) or EGL on Mesa's surfaceless platform. Both are off screen and need no
// display or GPU (llvmpipe); the rasteriser draws into its own framebuffers either way, so
// a context only has to be made current and hand out GL entry points. Neither library is
// linked: each is opened with dlopen when the first frame is rendered (both pull in LLVM,
// whose loading would add ~70 ms to every `formation` command).

#include <memory>
#include <string>

namespace formation {

/// Which GL context to render with.
enum class GlBackend {
  kAuto,    ///< OSMesa when it loads, else EGL
  kOsMesa,  ///< Mesa's OSMesa (libosmesa6)
  kEgl,     ///< EGL, Mesa's surfaceless platform (libegl1, libegl-mesa0, libgl1-mesa-dri)
};

/// Parses "auto", "osmesa" or "egl"; throws InputError naming `option` otherwise.
GlBackend ParseGlBackend(const std::string& text, const std::string& option);
/// "auto", "osmesa" or "egl".
const char* GlBackendName(GlBackend backend);

/// An off-screen OpenGL 3.3+ core context. Used by one thread at a time.
class GlContext {
 public:
  virtual ~GlContext() = default;
  /// Makes this context current on the calling thread; false when the library refused.
  virtual bool MakeCurrent() = 0;
  /// The address of a GL function ("glDrawArrays"), or null.
  virtual void* ProcAddress(const char* name) const = 0;
  /// kOsMesa or kEgl.
  virtual GlBackend backend() const = 0;
};

/// Creates a context and makes it current. kAuto tries OSMesa, then EGL. Throws InputError
/// saying why each backend tried failed and which Debian packages provide it.
std::unique_ptr<GlContext> CreateGlContext(GlBackend backend);

// The backends, for CreateGlContext: null and *why_not when unavailable.
std::unique_ptr<GlContext> CreateOsMesaContext(std::string* why_not);
std::unique_ptr<GlContext> CreateEglContext(std::string* why_not);

}  // namespace formation
