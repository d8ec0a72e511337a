// The EGL context: Mesa's surfaceless platform (EGL_MESA_platform_surfaceless), so neither a
// display nor a window nor a pbuffer is needed; a configless core context made current
// without a surface (EGL_KHR_no_config_context, EGL_KHR_surfaceless_context), drawing into the
// rasteriser's own framebuffers. llvmpipe comes from libgl1-mesa-dri.

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>

#include <cstdlib>
#include <cstring>
#include <mutex>

#include "render/gl_context.h"

namespace formation {
namespace {

constexpr const char* kPackages = "Debian: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri";

struct EglApi {
  decltype(&eglGetProcAddress) GetProcAddress = nullptr;
  decltype(&eglQueryString) QueryString = nullptr;
  decltype(&eglInitialize) Initialize = nullptr;
  decltype(&eglBindAPI) BindAPI = nullptr;
  decltype(&eglCreateContext) CreateContext = nullptr;
  decltype(&eglDestroyContext) DestroyContext = nullptr;
  decltype(&eglMakeCurrent) MakeCurrent = nullptr;
  decltype(&eglGetCurrentContext) GetCurrentContext = nullptr;
  decltype(&eglGetError) GetError = nullptr;
  EGLDisplay display = EGL_NO_DISPLAY;  // initialised once, shared by every context
  std::string error;                    // why EGL cannot be used, "" when it can
};

bool HasExtension(const char* list, const char* name) {
  if (!list) return false;
  const size_t length = std::strlen(name);
  for (const char* at = list; (at = std::strstr(at, name)); at += length) {
    if ((at == list || at[-1] == ' ') && (at[length] == ' ' || at[length] == '\0')) return true;
  }
  return false;
}

EglApi LoadEgl() {
  EglApi api;
  // FORMATION_EGL_LIBRARY names another library (or, in tests, none that exists).
  const char* name = std::getenv("FORMATION_EGL_LIBRARY");
  void* library = dlopen(name ? name : "libEGL.so.1", RTLD_NOW | RTLD_LOCAL);
  if (!library) {
    api.error = std::string("EGL is not available (") + kPackages + "): " + dlerror();
    return api;
  }
#define FORMATION_LOAD(field, symbol)                                         \
  api.field = reinterpret_cast<decltype(api.field)>(dlsym(library, #symbol)); \
  if (!api.field) {                                                           \
    api.error = "this libEGL lacks " #symbol;                                 \
    return api;                                                               \
  }
  FORMATION_LOAD(GetProcAddress, eglGetProcAddress)
  FORMATION_LOAD(QueryString, eglQueryString)
  FORMATION_LOAD(Initialize, eglInitialize)
  FORMATION_LOAD(BindAPI, eglBindAPI)
  FORMATION_LOAD(CreateContext, eglCreateContext)
  FORMATION_LOAD(DestroyContext, eglDestroyContext)
  FORMATION_LOAD(MakeCurrent, eglMakeCurrent)
  FORMATION_LOAD(GetCurrentContext, eglGetCurrentContext)
  FORMATION_LOAD(GetError, eglGetError)
#undef FORMATION_LOAD
  const char* client = api.QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!HasExtension(client, "EGL_MESA_platform_surfaceless")) {
    api.error = std::string("EGL has no Mesa surfaceless platform (") + kPackages + ")";
    return api;
  }
  const auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      api.GetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display) {
    api.display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  }
  EGLint major = 0, minor = 0;
  if (api.display == EGL_NO_DISPLAY || !api.Initialize(api.display, &major, &minor)) {
    api.error = std::string("EGL cannot initialise Mesa's surfaceless display (") + kPackages + ")";
    return api;
  }
  const char* display_extensions = api.QueryString(api.display, EGL_EXTENSIONS);
  for (const char* needed :
       {"EGL_KHR_no_config_context", "EGL_KHR_surfaceless_context", "EGL_KHR_create_context"}) {
    if (!HasExtension(display_extensions, needed)) {
      api.error = std::string("this EGL lacks ") + needed;
      return api;
    }
  }
  return api;
}

// Loaded and initialised once per process (dlopen'ed, never closed, never terminated: an
// eglTerminate would end every context of the display at once).
const EglApi& Egl() {
  static const EglApi api = LoadEgl();
  return api;
}

class EglContext final : public GlContext {
 public:
  explicit EglContext(EGLContext context) : context_(context) {}
  ~EglContext() override {
    const EglApi& egl = Egl();
    if (egl.GetCurrentContext() == context_) {
      egl.MakeCurrent(egl.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    egl.DestroyContext(egl.display, context_);
  }

  bool MakeCurrent() override {
    const EglApi& egl = Egl();
    return egl.MakeCurrent(egl.display, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) == EGL_TRUE;
  }
  void* ProcAddress(const char* name) const override {
    return reinterpret_cast<void*>(Egl().GetProcAddress(name));
  }
  GlBackend backend() const override { return GlBackend::kEgl; }

 private:
  EGLContext context_;
};

}  // namespace

std::unique_ptr<GlContext> CreateEglContext(std::string* why_not) {
  const EglApi& egl = Egl();
  if (!egl.error.empty()) {
    *why_not = egl.error;
    return nullptr;
  }
  // The bound API is per thread.
  if (!egl.BindAPI(EGL_OPENGL_API)) {
    *why_not = "EGL cannot bind the OpenGL API";
    return nullptr;
  }
  const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                               3,
                               EGL_CONTEXT_MINOR_VERSION,
                               3,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK,
                               EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                               EGL_NONE};
  EGLContext context =
      egl.CreateContext(egl.display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
  if (context == EGL_NO_CONTEXT) {
    char code[16];
    std::snprintf(code, sizeof(code), "0x%04x", static_cast<unsigned>(egl.GetError()));
    *why_not = std::string("EGL cannot create an OpenGL 3.3 core context (error ") + code + ")";
    return nullptr;
  }
  auto result = std::make_unique<EglContext>(context);
  if (!result->MakeCurrent()) {
    *why_not = "eglMakeCurrent without a surface failed";
    return nullptr;
  }
  return result;
}

}  // namespace formation
