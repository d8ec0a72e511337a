#include "sim/trajectory_csv.h"

#include <cerrno>
#include <cmath>
#include <cstring>

#include "common/error.h"
#include "common/number_format.h"

namespace formation {
namespace {

// Rows are formatted into memory and written in chunks of about this size.
constexpr size_t kFlushBytes = 1 << 20;

}  // namespace

const char kTrajectoryCsvHeader[] =
    "t,robot,x,y,v,theta,v_cmd,theta_cmd,x_ref,y_ref,e_x,e_y,distance,angle";

TrajectoryCsvWriter::TrajectoryCsvWriter(const Scene& scene, const std::string& path)
    : path_(path) {
  for (const RobotSpec& robot : scene.robots) {
    names_.push_back(robot.name);
    follows_.push_back(robot.follows.empty() ? -1 : *FindRobot(scene, robot.follows));
  }
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw InputError(path + ": cannot create the file: " + std::strerror(errno));
  buffer_.reserve(kFlushBytes + 4096);
  buffer_ += kTrajectoryCsvHeader;
  buffer_ += '\n';
}

TrajectoryCsvWriter::~TrajectoryCsvWriter() { Close(); }

bool TrajectoryCsvWriter::Record(double t, const RobotStates& states,
                                 const ControlOutput& control) {
  const auto add = [this](double value) {
    buffer_ += ',';
    AppendNumber(value, &buffer_);
  };
  for (int i = 0; i < states.size(); ++i) {
    AppendNumber(t, &buffer_);
    buffer_ += ',';
    buffer_ += names_[i];
    add(states.x[i]);
    add(states.y[i]);
    add(states.v[i]);
    add(states.theta[i]);
    add(control.commands.v_cmd[i]);
    add(control.commands.theta_cmd[i]);
    add(control.x_ref[i]);
    add(control.y_ref[i]);
    add(states.x[i] - control.x_ref[i]);
    add(states.y[i] - control.y_ref[i]);
    const int l = follows_[i];
    if (l < 0) {
      buffer_ += ",,\n";
      continue;
    }
    const double c = std::cos(states.theta[l]), s = std::sin(states.theta[l]);
    const double dx = states.x[l] - states.x[i], dy = states.y[l] - states.y[i];
    const double rx = c * dx + s * dy, ry = -s * dx + c * dy;
    add(std::hypot(rx, ry));
    add(std::atan2(ry, rx));
    buffer_ += '\n';
  }
  return buffer_.size() < kFlushBytes || Flush();
}

bool TrajectoryCsvWriter::Flush() {
  if (!file_) return false;
  if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) {
    error_ = path_ + ": write failed: " + std::strerror(errno);
    return false;
  }
  buffer_.clear();
  return true;
}

bool TrajectoryCsvWriter::Close() {
  if (!file_) return error_.empty();
  bool ok = Flush();
  if (std::fflush(file_) != 0 && ok) {
    error_ = path_ + ": write failed: " + std::strerror(errno);
    ok = false;
  }
  if (std::fclose(file_) != 0 && ok) {
    error_ = path_ + ": close failed: " + std::strerror(errno);
    ok = false;
  }
  file_ = nullptr;
  return ok;
}

}  // namespace formation
