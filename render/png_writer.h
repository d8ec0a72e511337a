#pragma once
// PNG frames written on worker threads while the next frame renders: encoding, not
// rasterising, is the usual bottleneck (see tools/BENCHMARKS.md). Every file is written to a
// temporary name and renamed, so a frame on disk is always whole.

#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "render/gl_rasterizer.h"

namespace formation {

/// PNG bytes of `image`; `fast` trades size for speed (libpng's fast compression).
std::vector<unsigned char> EncodePng(const Image& image, bool fast);

/// Writes `bytes` to `path` through `path.tmp` and a rename. Returns "" or the error.
std::string WriteFileWhole(const std::string& path, const std::vector<unsigned char>& bytes);

/// A pool of PNG encoders fed through a bounded queue.
class PngWriterPool {
 public:
  /// `threads` encoders (>= 1).
  PngWriterPool(int threads, bool fast);
  ~PngWriterPool();
  PngWriterPool(const PngWriterPool&) = delete;
  PngWriterPool& operator=(const PngWriterPool&) = delete;

  /// Queues `image` for `path`, waiting while the queue is full. False once a write failed.
  bool Write(Image image, const std::string& path);
  /// Waits for every queued frame; false (and error()) when any failed.
  bool Finish();
  std::string error() const;
  /// Total time the encoders spent encoding and writing [s].
  double busy_seconds() const;

 private:
  void Work();

  bool fast_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::pair<Image, std::string>> queue_;
  size_t capacity_;
  int active_ = 0;
  bool closing_ = false;
  std::string error_;
  double busy_ = 0.0;
  std::vector<std::thread> threads_;
};

}  // namespace formation
