#include "physics/tracker_csv.h"

#include <cerrno>
#include <cstring>

#include "common/error.h"
#include "common/number_format.h"

namespace formation {

const char kTrackerCsvHeader[] =
    "t,robot,v_cmd,theta_cmd,v_model,theta_model,v,theta,wheel_left_target,"
    "wheel_right_target,wheel_left,wheel_right";

TrackerCsvWriter::TrackerCsvWriter(const Scene& scene, const BulletPlant& plant,
                                   const std::string& path)
    : plant_(plant), path_(path) {
  for (const RobotSpec& robot : scene.robots) names_.push_back(robot.name);
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw InputError(path + ": cannot create the file: " + std::strerror(errno));
  buffer_ = std::string(kTrackerCsvHeader) + "\n";
}

TrackerCsvWriter::~TrackerCsvWriter() { Close(); }

bool TrackerCsvWriter::Record(double t, const RobotStates& states, const ControlOutput& control) {
  const std::vector<TrackerSample>& tracker = plant_.tracker();
  for (int i = 0; i < states.size(); ++i) {
    const TrackerSample& sample = tracker[i];
    AppendNumber(t, &buffer_);
    buffer_ += ',';
    buffer_ += names_[i];
    for (const double value :
         {control.commands.v_cmd[i], control.commands.theta_cmd[i], sample.v_model,
          sample.theta_model, states.v[i], states.theta[i], sample.wheel_left_target,
          sample.wheel_right_target, sample.wheel_left, sample.wheel_right}) {
      buffer_ += ',';
      AppendNumber(value, &buffer_);
    }
    buffer_ += '\n';
  }
  if (buffer_.size() < (1u << 16)) return error_.empty();
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) {
    error_ = path_ + ": write failed: " + std::strerror(errno);
  }
  buffer_.clear();
  return error_.empty();
}

bool TrackerCsvWriter::Close() {
  if (!file_) return error_.empty();
  if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size() &&
      error_.empty()) {
    error_ = path_ + ": write failed: " + std::strerror(errno);
  }
  if (std::fclose(file_) != 0 && error_.empty()) {
    error_ = path_ + ": close failed: " + std::strerror(errno);
  }
  file_ = nullptr;
  return error_.empty();
}

}  // namespace formation
