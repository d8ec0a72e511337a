#include "render/png_writer.h"

#include <png.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>

namespace formation {

std::vector<unsigned char> EncodePng(const Image& image, bool fast) {
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGBA;
  png.flags = fast ? PNG_IMAGE_FLAG_FAST : 0;
  png_alloc_size_t bytes = 0;
  // First call sizes the buffer, second fills it.
  if (!png_image_write_to_memory(&png, nullptr, &bytes, 0, image.rgba.data(), 0, nullptr)) {
    return {};
  }
  std::vector<unsigned char> out(bytes);
  if (!png_image_write_to_memory(&png, out.data(), &bytes, 0, image.rgba.data(), 0, nullptr)) {
    return {};
  }
  out.resize(bytes);
  return out;
}

std::string WriteFileWhole(const std::string& path, const std::vector<unsigned char>& bytes) {
  const std::string temporary = path + ".tmp";
  std::FILE* file = std::fopen(temporary.c_str(), "wb");
  if (!file) return temporary + ": cannot create: " + std::strerror(errno);
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
  const int write_errno = errno;
  const bool closed = std::fclose(file) == 0;
  if (!written || !closed) {
    std::remove(temporary.c_str());
    return path + ": write failed: " + std::strerror(written ? errno : write_errno);
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    return path + ": cannot rename into place: " + std::strerror(errno);
  }
  return "";
}

PngWriterPool::PngWriterPool(int threads, bool fast)
    : fast_(fast), capacity_(2 * static_cast<size_t>(std::max(1, threads))) {
  for (int i = 0; i < std::max(1, threads); ++i) threads_.emplace_back([this] { Work(); });
}

PngWriterPool::~PngWriterPool() { Finish(); }

bool PngWriterPool::Write(Image image, const std::string& path) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return queue_.size() < capacity_ || !error_.empty(); });
  if (!error_.empty()) return false;
  queue_.emplace_back(std::move(image), path);
  lock.unlock();
  changed_.notify_all();
  return true;
}

void PngWriterPool::Work() {
  for (;;) {
    std::pair<Image, std::string> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [this] { return !queue_.empty() || closing_; });
      if (queue_.empty()) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      ++active_;
    }
    changed_.notify_all();
    const auto start = std::chrono::steady_clock::now();
    const std::vector<unsigned char> bytes = EncodePng(job.first, fast_);
    const std::string failure =
        bytes.empty() ? job.second + ": PNG encoding failed" : WriteFileWhole(job.second, bytes);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --active_;
      busy_ += seconds;
      if (!failure.empty() && error_.empty()) error_ = failure;
    }
    changed_.notify_all();
  }
}

bool PngWriterPool::Finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  for (std::thread& thread : threads_) {
    if (thread.joinable()) thread.join();
  }
  threads_.clear();
  return error().empty();
}

std::string PngWriterPool::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

double PngWriterPool::busy_seconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return busy_;
}

}  // namespace formation
