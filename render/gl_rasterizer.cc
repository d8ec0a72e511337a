#include "render/gl_rasterizer.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <cstring>

#include "common/error.h"

namespace formation {
namespace {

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

GLuint Compile(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024];
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    throw InputError(std::string("renderer: shader does not compile: ") + log);
  }
  return shader;
}

GLuint Link(const char* vertex, const char* fragment) {
  const GLuint program = glCreateProgram();
  const GLuint vs = Compile(GL_VERTEX_SHADER, vertex), fs = Compile(GL_FRAGMENT_SHADER, fragment);
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) throw InputError("renderer: shader program does not link");
  return program;
}

}  // namespace

struct GlRasterizer::Impl {
  int width = 0, height = 0;
  OSMesaContext context = nullptr;
  std::vector<std::uint8_t> osmesa_buffer;  // the context's own framebuffer (unused pixels)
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
      for (int c = 0; c < 3; ++c) data.insert(data.end(), {p[c][0], p[c][1], p[c][2], n[0], n[1], n[2]});
    }
    UploadedMesh uploaded;
    glGenVertexArrays(1, &uploaded.vao);
    glGenBuffers(1, &uploaded.vbo);
    glBindVertexArray(uploaded.vao);
    glBindBuffer(GL_ARRAY_BUFFER, uploaded.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(),
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                          reinterpret_cast<void*>(3 * sizeof(float)));
    uploaded.vertices = static_cast<GLsizei>(data.size() / 6);
    meshes.push_back(uploaded);
  }

  void DrawColored(const std::vector<ColorVertex>& vertices, GLenum mode,
                   const Eigen::Matrix4f& transform) {
    if (vertices.empty()) return;
    glUseProgram(color_program);
    glUniformMatrix4fv(glGetUniformLocation(color_program, "transform"), 1, GL_FALSE,
                       transform.data());
    glBindVertexArray(stream_vao);
    glBindBuffer(GL_ARRAY_BUFFER, stream_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(ColorVertex)),
                 vertices.data(), GL_STREAM_DRAW);
    glDrawArrays(mode, 0, static_cast<GLsizei>(vertices.size()));
  }

  void DrawMeshes(const DrawList& list, bool translucent_pass) {
    glUseProgram(mesh_program);
    glUniformMatrix4fv(glGetUniformLocation(mesh_program, "view_projection"), 1, GL_FALSE,
                       list.view_projection.data());
    glUniform3f(glGetUniformLocation(mesh_program, "light"), list.light_direction.x(),
                list.light_direction.y(), list.light_direction.z());
    const GLint model = glGetUniformLocation(mesh_program, "model");
    const GLint color = glGetUniformLocation(mesh_program, "color");
    const GLint lit = glGetUniformLocation(mesh_program, "lit");
    for (const MeshDraw& draw : list.meshes) {
      const bool translucent = draw.color.a < 1.0f;
      if (translucent != translucent_pass) continue;
      const UploadedMesh& mesh = meshes[draw.mesh];
      glUniformMatrix4fv(model, 1, GL_FALSE, draw.model.data());
      glUniform4f(color, draw.color.r, draw.color.g, draw.color.b, draw.color.a);
      glUniform1i(lit, draw.lit ? 1 : 0);
      glBindVertexArray(mesh.vao);
      glDrawArrays(GL_TRIANGLES, 0, mesh.vertices);
    }
  }
};

GlRasterizer::GlRasterizer(int width, int height, const std::vector<const Mesh*>& meshes)
    : impl_(std::make_unique<Impl>()) {
  if (width < 16 || height < 16 || width > 8192 || height > 8192) {
    throw InputError("frame size " + std::to_string(width) + "x" + std::to_string(height) +
                     ": width and height must be in [16, 8192]");
  }
  Impl& impl = *impl_;
  impl.width = width, impl.height = height;
  const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                            OSMESA_STENCIL_BITS, 0, OSMESA_ACCUM_BITS, 0,
                            OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  impl.context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!impl.context) {
    throw InputError("renderer: OSMesa cannot create an OpenGL 3.3 core context (is Mesa's "
                     "libosmesa6 installed?)");
  }
  impl.osmesa_buffer.resize(static_cast<size_t>(width) * height * 4);
  if (!OSMesaMakeCurrent(impl.context, impl.osmesa_buffer.data(), GL_UNSIGNED_BYTE, width,
                         height)) {
    throw InputError("renderer: OSMesaMakeCurrent failed");
  }
  // Multisampled target, and a plain one to resolve into and read from.
  glGenFramebuffers(1, &impl.msaa_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, impl.msaa_fbo);
  glGenRenderbuffers(1, &impl.msaa_color);
  glBindRenderbuffer(GL_RENDERBUFFER, impl.msaa_color);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, kSamples, GL_RGBA8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, impl.msaa_color);
  glGenRenderbuffers(1, &impl.msaa_depth);
  glBindRenderbuffer(GL_RENDERBUFFER, impl.msaa_depth);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, kSamples, GL_DEPTH_COMPONENT24, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, impl.msaa_depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw InputError("renderer: the multisampled framebuffer is incomplete");
  }
  glGenFramebuffers(1, &impl.resolve_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, impl.resolve_fbo);
  glGenRenderbuffers(1, &impl.resolve_color);
  glBindRenderbuffer(GL_RENDERBUFFER, impl.resolve_color);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                            impl.resolve_color);
  impl.mesh_program = Link(kMeshVertexShader, kMeshFragmentShader);
  impl.color_program = Link(kColorVertexShader, kColorFragmentShader);
  glGenVertexArrays(1, &impl.stream_vao);
  glGenBuffers(1, &impl.stream_vbo);
  glBindVertexArray(impl.stream_vao);
  glBindBuffer(GL_ARRAY_BUFFER, impl.stream_vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(ColorVertex), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(ColorVertex),
                        reinterpret_cast<void*>(offsetof(ColorVertex, color)));
  for (const Mesh* mesh : meshes) impl.Upload(*mesh);
}

GlRasterizer::~GlRasterizer() {
  if (impl_->context) OSMesaDestroyContext(impl_->context);
}

std::string GlRasterizer::description() const {
  const auto text = [](GLenum name) {
    const GLubyte* value = glGetString(name);
    return value ? std::string(reinterpret_cast<const char*>(value)) : std::string("?");
  };
  return "OpenGL " + text(GL_VERSION) + ", " + text(GL_RENDERER);
}

void GlRasterizer::Render(const DrawList& list, Image* image) {
  Impl& impl = *impl_;
  FORMATION_DEMAND(list.width == impl.width && list.height == impl.height);
  OSMesaMakeCurrent(impl.context, impl.osmesa_buffer.data(), GL_UNSIGNED_BYTE, impl.width,
                    impl.height);
  glBindFramebuffer(GL_FRAMEBUFFER, impl.msaa_fbo);
  glViewport(0, 0, impl.width, impl.height);
  glClearColor(list.background.r, list.background.g, list.background.b, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glEnable(GL_MULTISAMPLE);
  // Opaque meshes, then everything translucent without writing depth, then text on top.
  glDepthMask(GL_TRUE);
  impl.DrawMeshes(list, false);
  glDepthMask(GL_FALSE);
  impl.DrawColored(list.triangles, GL_TRIANGLES, list.view_projection);
  glLineWidth(1.5f);
  impl.DrawColored(list.lines, GL_LINES, list.view_projection);
  impl.DrawMeshes(list, true);
  glDisable(GL_DEPTH_TEST);
  Eigen::Matrix4f pixels = Eigen::Matrix4f::Identity();
  pixels(0, 0) = 2.0f / static_cast<float>(impl.width);
  pixels(0, 3) = -1.0f;
  pixels(1, 1) = -2.0f / static_cast<float>(impl.height);
  pixels(1, 3) = 1.0f;
  impl.DrawColored(list.overlay, GL_TRIANGLES, pixels);
  glDepthMask(GL_TRUE);
  // Resolve the samples, read, and flip: GL rows come bottom-up.
  glBindFramebuffer(GL_READ_FRAMEBUFFER, impl.msaa_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, impl.resolve_fbo);
  glBlitFramebuffer(0, 0, impl.width, impl.height, 0, 0, impl.width, impl.height,
                    GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, impl.resolve_fbo);
  const size_t row = static_cast<size_t>(impl.width) * 4;
  impl.bottom_up.resize(row * impl.height);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, impl.width, impl.height, GL_RGBA, GL_UNSIGNED_BYTE, impl.bottom_up.data());
  image->width = impl.width;
  image->height = impl.height;
  image->rgba.resize(row * impl.height);
  for (int y = 0; y < impl.height; ++y) {
    std::memcpy(&image->rgba[row * y], &impl.bottom_up[row * (impl.height - 1 - y)], row);
  }
}

}  // namespace formation
