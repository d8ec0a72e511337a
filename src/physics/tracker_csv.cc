#include "physics/tracker_csv.h"

#include <array>

#include "common/number_format.h"

namespace formation {

const char kTrackerCsvHeader[] =
    "t,robot,v_cmd,theta_cmd,v_model,theta_model,v,theta,wheel_left_target,"
    "wheel_right_target,wheel_left,wheel_right,v_lag,theta_lag,clamped";

namespace {

// Robot i's tracker.csv values after t and robot.
std::array<double, kTrackerColumns> TrackerRow(int i, const RobotStates& states,
                                               const ControlOutput& control,
                                               const TrackerSample& sample) {
  return {control.commands.v_cmd[i],
          control.commands.theta_cmd[i],
          sample.v_model,
          sample.theta_model,
          states.v[i],
          states.theta[i],
          sample.wheel_left_target,
          sample.wheel_right_target,
          sample.wheel_left,
          sample.wheel_right,
          sample.v_lag,
          sample.theta_lag,
          sample.clamped ? 1.0 : 0.0};
}

}  // namespace

TrackerCsvWriter::TrackerCsvWriter(const Scene& scene, const RigidBodyPlant& plant,
                                   const std::string& path)
    : plant_(plant), file_(path) {
  for (const RobotSpec& robot : scene.robots) names_.push_back(robot.name);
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
    for (const double value : TrackerRow(i, states, control, sample)) {
      buffer_ += ',';
      AppendNumber(value, &buffer_);
    }
    buffer_ += '\n';
  }
  if (buffer_.size() < (1u << 16)) return file_.error().empty();
  const bool written = file_.Write(buffer_);
  buffer_.clear();
  return written;
}

bool TrackerCsvWriter::Close() {
  if (!buffer_.empty()) file_.Write(buffer_);
  buffer_.clear();
  return file_.Close();
}

TrackerColumns::TrackerColumns(const RigidBodyPlant& plant) : plant_(plant) {
  // The header's names after t and robot.
  std::string name;
  for (const char c : std::string(kTrackerCsvHeader) + ",") {
    if (c != ',') {
      name += c;
      continue;
    }
    if (name != "t" && name != "robot") table_.names.push_back(name);
    name.clear();
  }
  table_.columns.resize(table_.names.size());
}

bool TrackerColumns::Record(double t, const RobotStates& states, const ControlOutput& control) {
  const std::vector<TrackerSample>& tracker = plant_.tracker();
  for (int i = 0; i < states.size(); ++i) {
    table_.t.push_back(t);
    table_.robot.push_back(i);
    const std::array<double, kTrackerColumns> row = TrackerRow(i, states, control, tracker[i]);
    for (int c = 0; c < kTrackerColumns; ++c) table_.columns[c].push_back(row[c]);
  }
  return true;
}

}  // namespace formation
