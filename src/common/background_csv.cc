#include "common/background_csv.h"

#include <algorithm>

namespace formation {
namespace {

// A block holds about this many doubles (32 KiB: small blocks keep the writer close behind
// the simulation, so little is left to format when it ends); at most kMaxQueuedBlocks wait for
// the writer, after which Commit() waits too, so memory stays bounded on a slow disk.
constexpr size_t kBlockDoubles = 1 << 12;
constexpr size_t kMaxQueuedBlocks = 8;

}  // namespace

BackgroundCsvFile::BackgroundCsvFile(const std::string& path, const std::string& header,
                                     size_t sample_size, FormatSample format)
    : file_(path),
      sample_size_(sample_size),
      samples_per_block_(std::max<size_t>(1, kBlockDoubles / sample_size)),
      format_(std::move(format)) {
  if (!file_.Write(header + "\n")) error_ = file_.error();
  current_.reserve(samples_per_block_ * sample_size_);
  writer_ = std::thread([this] { WriterLoop(); });
}

BackgroundCsvFile::~BackgroundCsvFile() { Close(); }

std::string BackgroundCsvFile::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

double* BackgroundCsvFile::NextSample() {
  current_.resize(current_.size() + sample_size_);
  return current_.data() + current_.size() - sample_size_;
}

bool BackgroundCsvFile::Commit() {
  if (current_.size() >= samples_per_block_ * sample_size_) QueueCurrentBlock();
  std::lock_guard<std::mutex> lock(mutex_);
  return error_.empty();
}

void BackgroundCsvFile::QueueCurrentBlock() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return queue_.size() < kMaxQueuedBlocks || !error_.empty(); });
  queue_.push_back(std::move(current_));
  current_.clear();
  if (!free_blocks_.empty()) {
    current_ = std::move(free_blocks_.back());
    free_blocks_.pop_back();
    current_.clear();
  }
  lock.unlock();
  changed_.notify_all();
}

void BackgroundCsvFile::WriterLoop() {
  std::string text;
  for (;;) {
    Block block;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [this] { return !queue_.empty() || closing_; });
      if (queue_.empty()) return;
      block = std::move(queue_.front());
      queue_.pop_front();
    }
    changed_.notify_all();
    text.clear();
    for (size_t start = 0; start + sample_size_ <= block.size(); start += sample_size_) {
      format_(block.data() + start, &text);
    }
    const bool written = file_.Write(text);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!written && error_.empty()) error_ = file_.error();
    free_blocks_.push_back(std::move(block));
  }
}

bool BackgroundCsvFile::Close() {
  if (closed_) return error().empty();
  closed_ = true;
  if (!current_.empty()) QueueCurrentBlock();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  writer_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  if (!file_.Close() && error_.empty()) error_ = file_.error();
  return error_.empty();
}

}  // namespace formation
