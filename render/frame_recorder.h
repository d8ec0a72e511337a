#pragma once
// Frame image sequences: DIR/frame_00000.png, ... at `fps` frames per simulated second. Frame
// j shows the first logged sample at or after t = j/fps. Used while a run goes (as one of its
// trajectory sinks) and after the fact from a run directory (`formation render`), the same
// way, so both give the same frames.

#include <chrono>
#include <memory>
#include <string>

#include "common/progress_bar.h"
#include "core/trajectory_sink.h"
#include "render/frame_scene.h"
#include "render/gl_rasterizer.h"
#include "render/png_writer.h"

namespace formation {

/// How a sequence is written.
struct FrameSequenceOptions {
  RenderOptions render;
  std::string directory;            ///< where the frames go (created)
  double fps = 30.0;                ///< frames per simulated second, in (0, 1000]
  bool fast_png = true;             ///< libpng's fast compression (larger files, ~5x faster)
  int encoder_threads = 0;          ///< 0 = one less than the cores, at least one
  bool progress = false;            ///< frames/s on stderr when it is a terminal
  GlBackend gl = GlBackend::kAuto;  ///< the GL context (gl_context.h)
};

/// Renders and writes the frames of one sequence.
class FrameRecorder final : public TrajectorySink {
 public:
  /// Checks the directory (creates it; refuses one that cannot be written), loads every robot's
  /// model (shared across the run) and creates the GL context, all before any frame is
  /// written. Throws InputError.
  FrameRecorder(const Scene& scene, const FrameSequenceOptions& options, std::string label);
  ~FrameRecorder() override;

  /// A logged sample of a run (the TrajectorySink of `formation run --frames`).
  bool Record(double t, const RobotStates& states, const ControlOutput& control) override;
  /// A logged sample with the translucent ghost runs (a comparison's other backends), or none.
  bool RecordState(const FrameState& state, const std::vector<GhostState>& ghosts = {});
  std::string error() const override { return error_; }

  /// Waits for the encoders and writes DIR/timing.json (frame count, speed, which GL context
  /// rendered); false (and error()) when a frame or the timing could not be written.
  bool Finish();
  bool Close() override { return Finish(); }
  int frames() const { return next_frame_; }
  /// Wall time rendering (GL) and, summed over encoder threads, encoding and writing [s].
  double render_seconds() const { return render_seconds_; }
  double encode_seconds() const { return encoder_.busy_seconds(); }
  /// "egl: OpenGL 4.5 (Core Profile) Mesa ..., llvmpipe ...".
  std::string gl_description() const { return rasterizer_->description(); }

 private:
  // Throws InputError when even the most compressible frames of the sequence would not fit.
  void CheckRoomForFrames(const FrameSequenceOptions& options) const;

  FrameSequenceOptions options_;
  std::string label_;
  double duration_ = 0.0;
  std::unique_ptr<FrameScene> frame_scene_;
  std::unique_ptr<GlRasterizer> rasterizer_;
  PngWriterPool encoder_;
  int next_frame_ = 0;
  int total_frames_ = 0;
  double render_seconds_ = 0.0;
  std::string error_;
  std::chrono::steady_clock::time_point start_;
  ProgressBar progress_;
  bool timing_written_ = false;
};

/// Name of frame `index` in a sequence: frame_00042.png.
std::string FrameFileName(int index);

/// Encoder threads for `requested` (0 = automatic).
int EncoderThreads(int requested);

}  // namespace formation
