#include "sim/trajectory_csv.h"

#include <cmath>

#include "common/error.h"
#include "common/number_format.h"

namespace formation {
namespace {

// Values stored per robot per sample: x, y, v, theta, v_cmd, theta_cmd, x_ref, y_ref.
constexpr size_t kSampleFields = 8;
// A block holds about this many doubles (32 KiB: small blocks keep the writer close behind
// the simulation, so little is left to format when it ends); at most kMaxQueuedBlocks wait for the
// writer, after which Record() waits too, so memory stays bounded on a slow disk.
constexpr size_t kBlockDoubles = 1 << 12;
constexpr size_t kMaxQueuedBlocks = 8;

}  // namespace

const char kTrajectoryCsvHeader[] =
    "t,robot,x,y,v,theta,v_cmd,theta_cmd,x_ref,y_ref,e_x,e_y,distance,angle";

TrajectoryCsvWriter::TrajectoryCsvWriter(const Scene& scene, const std::string& path)
    : file_(path) {
  for (const RobotSpec& robot : scene.robots) {
    names_.push_back(robot.name);
    follows_.push_back(robot.follows_index);
  }
  sample_size_ = 1 + kSampleFields * names_.size();
  samples_per_block_ = std::max<size_t>(1, kBlockDoubles / sample_size_);
  if (!file_.Write(std::string(kTrajectoryCsvHeader) + "\n")) error_ = file_.error();
  current_.reserve(samples_per_block_ * sample_size_);
  writer_ = std::thread([this] { WriterLoop(); });
}

TrajectoryCsvWriter::~TrajectoryCsvWriter() { Close(); }

std::string TrajectoryCsvWriter::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

bool TrajectoryCsvWriter::Record(double t, const RobotStates& states,
                                 const ControlOutput& control) {
  current_.push_back(t);
  for (int i = 0; i < states.size(); ++i) {
    const double values[kSampleFields] = {states.x[i],
                                          states.y[i],
                                          states.v[i],
                                          states.theta[i],
                                          control.commands.v_cmd[i],
                                          control.commands.theta_cmd[i],
                                          control.x_ref[i],
                                          control.y_ref[i]};
    current_.insert(current_.end(), values, values + kSampleFields);
  }
  if (current_.size() >= samples_per_block_ * sample_size_) QueueCurrentBlock();
  std::lock_guard<std::mutex> lock(mutex_);
  return error_.empty();
}

void TrajectoryCsvWriter::QueueCurrentBlock() {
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

void TrajectoryCsvWriter::WriterLoop() {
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
    FormatBlock(block, &text);
    const bool written = file_.Write(text);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!written && error_.empty()) error_ = file_.error();
    free_blocks_.push_back(std::move(block));
  }
}

void TrajectoryCsvWriter::FormatBlock(const Block& block, std::string* text) const {
  const size_t robots = names_.size();
  const auto add = [text](double value) {
    *text += ',';
    AppendNumber(value, text);
  };
  for (size_t start = 0; start + sample_size_ <= block.size(); start += sample_size_) {
    const double t = block[start];
    const double* sample = block.data() + start + 1;
    for (size_t i = 0; i < robots; ++i) {
      const double* value = sample + kSampleFields * i;
      const double x = value[0], y = value[1], x_ref = value[6], y_ref = value[7];
      AppendNumber(t, text);
      *text += ',';
      *text += names_[i];
      for (size_t field = 0; field < kSampleFields; ++field) add(value[field]);
      add(x - x_ref);
      add(y - y_ref);
      const int l = follows_[i];
      if (l < 0) {
        *text += ",,\n";
        continue;
      }
      const double* followed = sample + kSampleFields * l;
      const double c = std::cos(followed[3]), s = std::sin(followed[3]);
      const double dx = followed[0] - x, dy = followed[1] - y;
      const double rx = c * dx + s * dy, ry = -s * dx + c * dy;
      add(std::hypot(rx, ry));
      add(std::atan2(ry, rx));
      *text += '\n';
    }
  }
}

bool TrajectoryCsvWriter::Close() {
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
