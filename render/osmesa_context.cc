// The OSMesa context. Its few entry points are declared here, not taken from GL/osmesa.h:
// the build then needs no OSMesa headers, and keeps working on distributions whose Mesa
// (25.1 and later) no longer ships OSMesa at all.

#include <dlfcn.h>

#include <cstdlib>
#include <vector>

#include "render/gl_context.h"

namespace formation {
namespace {

// OSMesa's ABI (osmesa.h, Mesa 11 and later).
using OSMesaContext = struct osmesa_context*;
using CreateContextAttribsFn = OSMesaContext (*)(const int* attributes, OSMesaContext share);
using MakeCurrentFn = unsigned char (*)(OSMesaContext, void* buffer, unsigned type, int width,
                                        int height);
using DestroyContextFn = void (*)(OSMesaContext);
using GetProcAddressFn = void* (*)(const char* name);
constexpr int kFormat = 0x22, kRgba = 0x1908, kDepthBits = 0x30, kStencilBits = 0x31,
              kAccumBits = 0x32, kProfile = 0x33, kCoreProfile = 0x34, kMajorVersion = 0x36,
              kMinorVersion = 0x37;
constexpr unsigned kUnsignedByte = 0x1401;
// The context's own framebuffer is never drawn in (the rasteriser has its own), so it is small.
constexpr int kDefaultFramebufferSize = 16;

struct OsMesaApi {
  CreateContextAttribsFn CreateContextAttribs = nullptr;
  MakeCurrentFn MakeCurrent = nullptr;
  DestroyContextFn DestroyContext = nullptr;
  GetProcAddressFn GetProcAddress = nullptr;
  std::string error;  // why loading failed, "" when it worked
};

OsMesaApi LoadOsMesa() {
  OsMesaApi api;
  // FORMATION_OSMESA_LIBRARY names another library (or, in tests, none that exists).
  std::vector<std::string> names = {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"};
  if (const char* chosen = std::getenv("FORMATION_OSMESA_LIBRARY")) names = {chosen};
  void* library = nullptr;
  std::string why;
  for (const std::string& name : names) {
    if ((library = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL))) break;
    why = dlerror();
  }
  if (!library) {
    api.error =
        "OSMesa is not available (Debian: apt-get install libosmesa6; Mesa 25.1 and "
        "later have none, use --gl egl): " +
        why;
    return api;
  }
  api.CreateContextAttribs =
      reinterpret_cast<CreateContextAttribsFn>(dlsym(library, "OSMesaCreateContextAttribs"));
  api.MakeCurrent = reinterpret_cast<MakeCurrentFn>(dlsym(library, "OSMesaMakeCurrent"));
  api.DestroyContext = reinterpret_cast<DestroyContextFn>(dlsym(library, "OSMesaDestroyContext"));
  api.GetProcAddress = reinterpret_cast<GetProcAddressFn>(dlsym(library, "OSMesaGetProcAddress"));
  if (!api.CreateContextAttribs || !api.MakeCurrent || !api.DestroyContext || !api.GetProcAddress) {
    api.error = "this OSMesa lacks OSMesaCreateContextAttribs (Mesa 11 or later needed)";
  }
  return api;
}

// Loaded once per process (dlopen'ed, never closed).
const OsMesaApi& OsMesa() {
  static const OsMesaApi api = LoadOsMesa();
  return api;
}

class OsMesaContext final : public GlContext {
 public:
  explicit OsMesaContext(OSMesaContext context)
      : context_(context), buffer_(4 * kDefaultFramebufferSize * kDefaultFramebufferSize) {}
  ~OsMesaContext() override { OsMesa().DestroyContext(context_); }

  bool MakeCurrent() override {
    return OsMesa().MakeCurrent(context_, buffer_.data(), kUnsignedByte, kDefaultFramebufferSize,
                                kDefaultFramebufferSize) != 0;
  }
  void* ProcAddress(const char* name) const override { return OsMesa().GetProcAddress(name); }
  GlBackend backend() const override { return GlBackend::kOsMesa; }

 private:
  OSMesaContext context_;
  std::vector<unsigned char> buffer_;
};

}  // namespace

std::unique_ptr<GlContext> CreateOsMesaContext(std::string* why_not) {
  const OsMesaApi& api = OsMesa();
  if (!api.error.empty()) {
    *why_not = api.error;
    return nullptr;
  }
  const int attributes[] = {kFormat,       kRgba, kDepthBits, 24,           kStencilBits,  0,
                            kAccumBits,    0,     kProfile,   kCoreProfile, kMajorVersion, 3,
                            kMinorVersion, 3,     0};
  OSMesaContext context = api.CreateContextAttribs(attributes, nullptr);
  if (!context) {
    *why_not = "OSMesa cannot create an OpenGL 3.3 core context";
    return nullptr;
  }
  auto result = std::make_unique<OsMesaContext>(context);
  if (!result->MakeCurrent()) {
    *why_not = "OSMesaMakeCurrent failed";
    return nullptr;
  }
  return result;
}

}  // namespace formation
