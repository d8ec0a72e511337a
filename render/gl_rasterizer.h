#pragma once
// Stage 2 of rendering (like MuJoCo's mjr): a DrawList rasterised off screen (Mesa's llvmpipe
// through OSMesa or EGL, gl_context.h: no display, no GPU) into RGBA pixels, with 4×
// multisampling. The recipe of MuJoCo's sample/record.cc: make a context, render into a
// multisampled framebuffer, resolve, read the pixels, flip the rows (GL's come bottom-up).
// The pixels do not depend on the context: both draw into the same framebuffers.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "model/mesh.h"
#include "render/frame_scene.h"
#include "render/gl_context.h"

namespace formation {

/// An RGBA image, rows top to bottom.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  ///< 4 bytes a pixel

  /// The pixel at column x, row y (from the top).
  const std::uint8_t* at(int x, int y) const {
    return &rgba[4 * (static_cast<size_t>(y) * width + x)];
  }
};

/// An off-screen OpenGL 3.3+ core context with the robot meshes uploaded. One per thread.
class GlRasterizer {
 public:
  /// Creates the context (`backend`, see CreateGlContext) and framebuffers for width × height
  /// pixels. Throws InputError when no GL 3.3+ core context can be had or the size is not in
  /// [16, 8192].
  GlRasterizer(int width, int height, const std::vector<const Mesh*>& meshes,
               GlBackend backend = GlBackend::kAuto);
  ~GlRasterizer();
  GlRasterizer(const GlRasterizer&) = delete;
  GlRasterizer& operator=(const GlRasterizer&) = delete;

  /// Draws `list` (whose size must be this rasteriser's) into *image.
  void Render(const DrawList& list, Image* image);
  /// The context in use: kOsMesa or kEgl.
  GlBackend backend() const;
  /// "egl: OpenGL 4.5 (Core Profile) Mesa 22.3.6, llvmpipe ..." for logs.
  std::string description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace formation
