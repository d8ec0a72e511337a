#include "render/gl_context.h"

#include "common/error.h"

namespace formation {

GlBackend ParseGlBackend(const std::string& text, const std::string& option) {
  if (text == "auto") return GlBackend::kAuto;
  if (text == "osmesa") return GlBackend::kOsMesa;
  if (text == "egl") return GlBackend::kEgl;
  throw InputError(option + " " + text + ": unknown GL backend (auto, osmesa or egl)");
}

const char* GlBackendName(GlBackend backend) {
  switch (backend) {
    case GlBackend::kAuto:
      return "auto";
    case GlBackend::kOsMesa:
      return "osmesa";
    case GlBackend::kEgl:
      return "egl";
  }
  return "?";
}

std::unique_ptr<GlContext> CreateGlContext(GlBackend backend) {
  std::string osmesa_why, egl_why;
  if (backend != GlBackend::kEgl) {
    if (auto context = CreateOsMesaContext(&osmesa_why)) return context;
    if (backend == GlBackend::kOsMesa) throw InputError("renderer: " + osmesa_why);
  }
  if (auto context = CreateEglContext(&egl_why)) return context;
  if (backend == GlBackend::kEgl) throw InputError("renderer: " + egl_why);
  throw InputError("renderer: no OpenGL context: " + osmesa_why + "; and " + egl_why);
}

}  // namespace formation
