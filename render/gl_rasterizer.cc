#include "render/gl_rasterizer.h"

// Prototypes only, for decltype: every entry point comes from the context's GetProcAddress.
#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

#include <cstring>

#include "common/error.h"
#include "render/gl_context.h"

namespace formation {
namespace {

#define FORMATION_GL_FUNCTIONS(X)                                                                 \
  X(AttachShader)                                                                                 \
  X(BindBuffer) X(BindFramebuffer) X(BindRenderbuffer) X(BindVertexArray) X(BlendFunc)            \
      X(BlitFramebuffer) X(BufferData) X(CheckFramebufferStatus) X(Clear) X(ClearColor)           \
          X(CompileShader) X(CreateProgram) X(CreateShader) X(DeleteShader) X(DepthFunc)          \
              X(DepthMask) X(Disable) X(DrawArrays) X(Enable) X(EnableVertexAttribArray)          \
                  X(FramebufferRenderbuffer) X(GenBuffers) X(GenFramebuffers) X(GenRenderbuffers) \
                      X(GenVertexArrays) X(GetProgramiv) X(GetShaderInfoLog) X(GetShaderiv)       \
                          X(GetString) X(GetUniformLocation) X(LineWidth) X(LinkProgram)          \
                              X(PixelStorei) X(ReadPixels) X(RenderbufferStorage)                 \
                                  X(RenderbufferStorageMultisample) X(ShaderSource) X(Uniform1i)  \
                                      X(Uniform3f) X(Uniform4f) X(UniformMatrix4fv) X(UseProgram) \
                                          X(VertexAttribPointer) X(Viewport)

// The GL entry points of one context.
struct GlFunctions {
#define FORMATION_DECLARE(name) decltype(&::gl##name) name = nullptr;
  FORMATION_GL_FUNCTIONS(FORMATION_DECLARE)
#undef FORMATION_DECLARE
};

GlFunctions LoadGlFunctions(const GlContext& context) {
  GlFunctions gl;
#define FORMATION_LOAD(name)                                                          \
  gl.name = reinterpret_cast<decltype(&::gl##name)>(context.ProcAddress("gl" #name)); \
  if (!gl.name) {                                                                     \
    throw InputError(std::string("renderer: ") + GlBackendName(context.backend()) +   \
                     " does not provide gl" #name);                                   \
  }
  FORMATION_GL_FUNCTIONS(FORMATION_LOAD)
#undef FORMATION_LOAD
  return gl;
}

constexpr int kSamples = 4;  // multisampling

const char* const kMeshVertexShader = R"glsl(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 view_projection;
uniform mat4 model;
out vec3 world_normal;
void main() {
  world_normal = mat3(model) * normal;
  gl_Position = view_projection * model * vec4(position, 1.0);
}
)glsl";

// Two-sided Lambert with ambient: reads well from any camera, whatever the mesh winding.
const char* const kMeshFragmentShader = R"glsl(#version 330 core
in vec3 world_normal;
uniform vec4 color;
uniform vec3 light;
uniform int lit;
out vec4 fragment;
void main() {
  if (lit == 0) { fragment = color; return; }
  float diffuse = abs(dot(normalize(world_normal), light));
  fragment = vec4(color.rgb * (0.38 + 0.62 * diffuse), color.a);
}
)glsl";

const char* const kColorVertexShader = R"glsl(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec4 color;
uniform mat4 transform;
out vec4 vertex_color;
void main() {
  vertex_color = color;
  gl_Position = transform * vec4(position, 1.0);
}
)glsl";

const char* const kColorFragmentShader = R"glsl(#version 330 core
in vec4 vertex_color;
out vec4 fragment;
void main() { fragment = vertex_color; }
)glsl";

GLuint Compile(const GlFunctions& gl, GLenum type, const char* source) {
  const GLuint shader = gl.CreateShader(type);
  gl.ShaderSource(shader, 1, &source, nullptr);
  gl.CompileShader(shader);
  GLint ok = 0;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024];
    gl.GetShaderInfoLog(shader, sizeof(log), nullptr, log);
    throw InputError(std::string("renderer: shader does not compile: ") + log);
  }
  return shader;
}

GLuint Link(const GlFunctions& gl, const char* vertex, const char* fragment) {
  const GLuint program = gl.CreateProgram();
  const GLuint vs = Compile(gl, GL_VERTEX_SHADER, vertex);
  const GLuint fs = Compile(gl, GL_FRAGMENT_SHADER, fragment);
  gl.AttachShader(program, vs);
  gl.AttachShader(program, fs);
  gl.LinkProgram(program);
  gl.DeleteShader(vs);
  gl.DeleteShader(fs);
  GLint ok = 0;
  gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) throw InputError("renderer: shader program does not link");
  return program;
}

}  // namespace

struct GlRasterizer::Impl {
  int width = 0, height = 0;
  std::unique_ptr<GlContext> context;
  GlFunctions gl;
  GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth = 0;
  GLuint resolve_fbo = 0, resolve_color = 0;
  GLuint mesh_program = 0, color_program = 0;
  GLuint stream_vao = 0, stream_vbo = 0;
  struct UploadedMesh {
    GLuint vao = 0, vbo = 0;
    GLsizei vertices = 0;
  };
  std::vector<UploadedMesh> meshes;
  std::vector<std::uint8_t> bottom_up;

  void Upload(const Mesh& mesh) {
    // Flat shading: three vertices per triangle, each with the triangle's normal.
    std::vector<float> data;
    data.reserve(static_cast<size_t>(mesh.triangle_count()) * 18);
    for (int t = 0; t < mesh.triangle_count(); ++t) {
      const float* p[3];
      for (int c = 0; c < 3; ++c) p[c] = &mesh.positions[3 * mesh.indices[3 * t + c]];
      const float e1[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
      const float e2[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
      const float n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                          e1[0] * e2[1] - e1[1] * e2[0]};
      for (int c = 0; c < 3; ++c)
        data.insert(data.end(), {p[c][0], p[c][1], p[c][2], n[0], n[1], n[2]});
    }
    UploadedMesh uploaded;
    gl.GenVertexArrays(1, &uploaded.vao);
    gl.GenBuffers(1, &uploaded.vbo);
    gl.BindVertexArray(uploaded.vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, uploaded.vbo);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)),
                  data.data(), GL_STATIC_DRAW);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    gl.EnableVertexAttribArray(1);
    gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                           reinterpret_cast<void*>(3 * sizeof(float)));
    uploaded.vertices = static_cast<GLsizei>(data.size() / 6);
    meshes.push_back(uploaded);
  }

  void DrawColored(const std::vector<ColorVertex>& vertices, GLenum mode,
                   const Eigen::Matrix4f& transform) {
    if (vertices.empty()) return;
    gl.UseProgram(color_program);
    gl.UniformMatrix4fv(gl.GetUniformLocation(color_program, "transform"), 1, GL_FALSE,
                        transform.data());
    gl.BindVertexArray(stream_vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, stream_vbo);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(ColorVertex)),
                  vertices.data(), GL_STREAM_DRAW);
    gl.DrawArrays(mode, 0, static_cast<GLsizei>(vertices.size()));
  }

  void DrawMeshes(const DrawList& list, bool translucent_pass) {
    gl.UseProgram(mesh_program);
    gl.UniformMatrix4fv(gl.GetUniformLocation(mesh_program, "view_projection"), 1, GL_FALSE,
                        list.view_projection.data());
    gl.Uniform3f(gl.GetUniformLocation(mesh_program, "light"), list.light_direction.x(),
                 list.light_direction.y(), list.light_direction.z());
    const GLint model = gl.GetUniformLocation(mesh_program, "model");
    const GLint color = gl.GetUniformLocation(mesh_program, "color");
    const GLint lit = gl.GetUniformLocation(mesh_program, "lit");
    for (const MeshDraw& draw : list.meshes) {
      const bool translucent = draw.color.a < 1.0f;
      if (translucent != translucent_pass) continue;
      const UploadedMesh& mesh = meshes[draw.mesh];
      gl.UniformMatrix4fv(model, 1, GL_FALSE, draw.model.data());
      gl.Uniform4f(color, draw.color.r, draw.color.g, draw.color.b, draw.color.a);
      gl.Uniform1i(lit, draw.lit ? 1 : 0);
      gl.BindVertexArray(mesh.vao);
      gl.DrawArrays(GL_TRIANGLES, 0, mesh.vertices);
    }
  }
};

GlRasterizer::GlRasterizer(int width, int height, const std::vector<const Mesh*>& meshes,
                           GlBackend backend)
    : impl_(std::make_unique<Impl>()) {
  if (width < 16 || height < 16 || width > 8192 || height > 8192) {
    throw InputError("frame size " + std::to_string(width) + "x" + std::to_string(height) +
                     ": width and height must be in [16, 8192]");
  }
  Impl& impl = *impl_;
  impl.width = width, impl.height = height;
  impl.context = CreateGlContext(backend);
  impl.gl = LoadGlFunctions(*impl.context);
  const GlFunctions& gl = impl.gl;
  // Multisampled target, and a plain one to resolve into and read from.
  gl.GenFramebuffers(1, &impl.msaa_fbo);
  gl.BindFramebuffer(GL_FRAMEBUFFER, impl.msaa_fbo);
  gl.GenRenderbuffers(1, &impl.msaa_color);
  gl.BindRenderbuffer(GL_RENDERBUFFER, impl.msaa_color);
  gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, kSamples, GL_RGBA8, width, height);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                             impl.msaa_color);
  gl.GenRenderbuffers(1, &impl.msaa_depth);
  gl.BindRenderbuffer(GL_RENDERBUFFER, impl.msaa_depth);
  gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, kSamples, GL_DEPTH_COMPONENT24, width, height);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, impl.msaa_depth);
  if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw InputError("renderer: the multisampled framebuffer is incomplete");
  }
  gl.GenFramebuffers(1, &impl.resolve_fbo);
  gl.BindFramebuffer(GL_FRAMEBUFFER, impl.resolve_fbo);
  gl.GenRenderbuffers(1, &impl.resolve_color);
  gl.BindRenderbuffer(GL_RENDERBUFFER, impl.resolve_color);
  gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                             impl.resolve_color);
  impl.mesh_program = Link(gl, kMeshVertexShader, kMeshFragmentShader);
  impl.color_program = Link(gl, kColorVertexShader, kColorFragmentShader);
  gl.GenVertexArrays(1, &impl.stream_vao);
  gl.GenBuffers(1, &impl.stream_vbo);
  gl.BindVertexArray(impl.stream_vao);
  gl.BindBuffer(GL_ARRAY_BUFFER, impl.stream_vbo);
  gl.EnableVertexAttribArray(0);
  gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(ColorVertex), nullptr);
  gl.EnableVertexAttribArray(1);
  gl.VertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(ColorVertex),
                         reinterpret_cast<void*>(offsetof(ColorVertex, color)));
  for (const Mesh* mesh : meshes) impl.Upload(*mesh);
}

GlRasterizer::~GlRasterizer() = default;

GlBackend GlRasterizer::backend() const { return impl_->context->backend(); }

std::string GlRasterizer::description() const {
  const GlFunctions& gl = impl_->gl;
  const auto text = [&gl](GLenum name) {
    const GLubyte* value = gl.GetString(name);
    return value ? std::string(reinterpret_cast<const char*>(value)) : std::string("?");
  };
  return std::string(GlBackendName(backend())) + ": OpenGL " + text(GL_VERSION) + ", " +
         text(GL_RENDERER);
}

void GlRasterizer::Render(const DrawList& list, Image* image) {
  Impl& impl = *impl_;
  FORMATION_DEMAND(list.width == impl.width && list.height == impl.height);
  const GlFunctions& gl = impl.gl;
  if (!impl.context->MakeCurrent()) {
    throw InputError(std::string("renderer: ") + GlBackendName(backend()) +
                     " cannot make its context current");
  }
  gl.BindFramebuffer(GL_FRAMEBUFFER, impl.msaa_fbo);
  gl.Viewport(0, 0, impl.width, impl.height);
  gl.ClearColor(list.background.r, list.background.g, list.background.b, 1.0f);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LEQUAL);
  gl.Enable(GL_BLEND);
  gl.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  gl.Enable(GL_MULTISAMPLE);
  // Opaque meshes, then everything translucent without writing depth, then text on top.
  gl.DepthMask(GL_TRUE);
  impl.DrawMeshes(list, false);
  gl.DepthMask(GL_FALSE);
  impl.DrawColored(list.triangles, GL_TRIANGLES, list.view_projection);
  gl.LineWidth(1.5f);
  impl.DrawColored(list.lines, GL_LINES, list.view_projection);
  impl.DrawMeshes(list, true);
  gl.Disable(GL_DEPTH_TEST);
  Eigen::Matrix4f pixels = Eigen::Matrix4f::Identity();
  pixels(0, 0) = 2.0f / static_cast<float>(impl.width);
  pixels(0, 3) = -1.0f;
  pixels(1, 1) = -2.0f / static_cast<float>(impl.height);
  pixels(1, 3) = 1.0f;
  impl.DrawColored(list.overlay, GL_TRIANGLES, pixels);
  gl.DepthMask(GL_TRUE);
  // Resolve the samples, read, and flip: GL rows come bottom-up.
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, impl.msaa_fbo);
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, impl.resolve_fbo);
  gl.BlitFramebuffer(0, 0, impl.width, impl.height, 0, 0, impl.width, impl.height,
                     GL_COLOR_BUFFER_BIT, GL_NEAREST);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, impl.resolve_fbo);
  const size_t row = static_cast<size_t>(impl.width) * 4;
  impl.bottom_up.resize(row * impl.height);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadPixels(0, 0, impl.width, impl.height, GL_RGBA, GL_UNSIGNED_BYTE, impl.bottom_up.data());
  image->width = impl.width;
  image->height = impl.height;
  image->rgba.resize(row * impl.height);
  for (int y = 0; y < impl.height; ++y) {
    std::memcpy(&image->rgba[row * y], &impl.bottom_up[row * (impl.height - 1 - y)], row);
  }
}

}  // namespace formation
