#include "render/frame_recorder.h"


#include <cmath>
#include <cstdio>
#include <filesystem>

#include "common/error.h"
#include "common/number_format.h"
#include "common/output_file.h"
#include "common/worker_pool.h"
#include "model/robot_model.h"

namespace formation {
namespace fs = std::filesystem;

// Frame times are compared with logged sample times written as k·dt.
constexpr double kFrameTimeSlack = 1e-9;  // [s]

std::string FrameFileName(int index) {
  char name[32];
  std::snprintf(name, sizeof(name), "frame_%05d.png", index);
  return name;
}

int EncoderThreads(int requested) {
  if (requested > 0) return requested;
  return std::max(1, CoreCount() - 1);
}

FrameRecorder::FrameRecorder(const Scene& scene, const FrameSequenceOptions& options,
                             std::string label)
    : options_(options),
      label_(std::move(label)),
      duration_(scene.time.duration),
      encoder_(EncoderThreads(options.encoder_threads), options.fast_png),
      progress_(options.progress) {
  if (!(options.fps > 0.0 && options.fps <= 1000.0)) {
    throw InputError("--fps " + FormatNumber(options.fps) + ": must be in (0, 1000]");
  }
  const double frames = std::floor(duration_ * options.fps + kFrameTimeSlack) + 1.0;
  if (frames > 1e8) {  // frame numbers are 5+ digits and ints; no one watches 10^8 frames
    throw InputError("--fps " + FormatNumber(options.fps) + ": " + FormatNumber(frames) +
                     " frames for " + FormatNumber(duration_) + " s; at most 1e8 are supported");
  }
  total_frames_ = static_cast<int>(frames);
  CheckRoomForFrames(options);
  std::error_code error;
  fs::create_directories(options.directory, error);
  if (error || !fs::is_directory(options.directory)) {
    throw InputError(options.directory + ": cannot create the frames directory" +
                     (error ? ": " + error.message() : ""));
  }
  const fs::path probe = fs::path(options.directory) / ".write_test";
  if (std::FILE* file = std::fopen(probe.c_str(), "wb")) {
    std::fclose(file);
    fs::remove(probe, error);
  } else {
    throw InputError(options.directory + ": the frames directory is not writable");
  }
  frame_scene_ = std::make_unique<FrameScene>(scene, SceneRobotModels(scene), options.render);
  rasterizer_ = std::make_unique<GlRasterizer>(options.render.width, options.render.height,
                                               frame_scene_->meshes(), options.gl);
  start_ = std::chrono::steady_clock::now();
}

FrameRecorder::~FrameRecorder() { encoder_.Finish(); }

void FrameRecorder::CheckRoomForFrames(const FrameSequenceOptions& options) const {
  // The sparsest frames measured (top camera, plain floor) compress to ~0.9 % of their RGBA
  // bytes; 0.5 % is a floor, so a refusal means the sequence cannot fit.
  constexpr double kLeastPngRatio = 0.005;
  const double needed = static_cast<double>(total_frames_) * options.render.width *
                        options.render.height * 4.0 * kLeastPngRatio;
  const double available = AvailableBytesFor(options.directory);
  if (available >= 0 && needed > available) {
    char text[320];
    std::snprintf(text, sizeof(text),
                  ": %d frames of %dx%d need at least %.3g GB but only %.3g GB are free; lower "
                  "--fps or --size, or shorten the run",
                  total_frames_, options.render.width, options.render.height, needed / 1e9,
                  available / 1e9);
    throw InputError(options.directory + text);
  }
}

bool FrameRecorder::Record(double t, const RobotStates& states, const ControlOutput& control) {
  FrameState state;
  state.t = t;
  state.robots.resize(states.size());
  for (int i = 0; i < states.size(); ++i) {
    state.robots[i] = {states.x[i], states.y[i], states.theta[i], control.x_ref[i],
                       control.y_ref[i]};
  }
  return RecordState(state);
}

bool FrameRecorder::RecordState(const FrameState& state, const std::vector<GhostState>& ghosts) {
  frame_scene_->Observe(state, ghosts);
  while (next_frame_ < total_frames_ &&
         static_cast<double>(next_frame_) / options_.fps <= state.t + kFrameTimeSlack) {
    const auto start = std::chrono::steady_clock::now();
    Image image;
    rasterizer_->Render(frame_scene_->Build(label_), &image);
    render_seconds_ +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::string path = (fs::path(options_.directory) / FrameFileName(next_frame_)).string();
    if (!encoder_.Write(std::move(image), path)) {
      error_ = encoder_.error();
      return false;
    }
    ++next_frame_;
    if (progress_.Due()) {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      char detail[80];
      std::snprintf(detail, sizeof(detail), "frames %d / %d, %.1f frames/s", next_frame_,
                    total_frames_, next_frame_ / std::max(elapsed, 1e-9));
      progress_.Update(static_cast<double>(next_frame_) / std::max(1, total_frames_), detail);
    }
  }
  return true;
}

bool FrameRecorder::Finish() {
  const bool ok = encoder_.Finish();
  progress_.Finish();
  if (!ok && error_.empty()) error_ = encoder_.error();
  if (ok && error_.empty() && !timing_written_) {
    timing_written_ = true;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const int frames = std::max(1, next_frame_);
    const std::string timing =
        "{\n  \"frames\": " + std::to_string(next_frame_) +
        ",\n  \"fps\": " + FormatNumber(options_.fps) +
        ",\n  \"wall_time\": " + FormatNumber(wall) +
        ",\n  \"frames_per_second\": " + FormatNumber(next_frame_ / std::max(wall, 1e-9)) +
        ",\n  \"render_ms_per_frame\": " + FormatNumber(1e3 * render_seconds_ / frames) +
        ",\n  \"encode_ms_per_frame\": " + FormatNumber(1e3 * encode_seconds() / frames) +
        ",\n  \"gl\": " + JsonString(GlBackendName(rasterizer_->backend())) +
        ",\n  \"gl_renderer\": " + JsonString(rasterizer_->description()) + "\n}\n";
    error_ = WriteFileAtomically((fs::path(options_.directory) / "timing.json").string(), timing);
  }
  return ok && error_.empty();
}

}  // namespace formation
