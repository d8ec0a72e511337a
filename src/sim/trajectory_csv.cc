#include "sim/trajectory_csv.h"

#include <algorithm>
#include <cmath>

#include "common/number_format.h"
#include "sim/simulator.h"

namespace formation {
namespace {

// Values stored per robot per sample: x, y, v, theta, v_cmd, theta_cmd, x_ref, y_ref.
constexpr size_t kSampleFields = 8;
// perceived.csv: x, y, v, theta, heading_rate, x_ref, y_ref, message_age.
constexpr size_t kPerceivedFields = 8;

std::vector<std::string> RobotNames(const Scene& scene) {
  std::vector<std::string> names;
  for (const RobotSpec& robot : scene.robots) names.push_back(robot.name);
  return names;
}

std::vector<int> FollowedIndices(const Scene& scene) {
  std::vector<int> follows;
  for (const RobotSpec& robot : scene.robots) follows.push_back(robot.follows_index);
  return follows;
}

}  // namespace

void MeasuredFormation(double x, double y, double x_l, double y_l, double theta_l, double* distance,
                       double* angle) {
  const double c = std::cos(theta_l), s = std::sin(theta_l);
  const double dx = x_l - x, dy = y_l - y;
  const double rx = c * dx + s * dy, ry = -s * dx + c * dy;
  *distance = std::hypot(rx, ry);
  *angle = std::atan2(ry, rx);
}

const char kTrajectoryCsvHeader[] =
    "t,robot,x,y,v,theta,v_cmd,theta_cmd,x_ref,y_ref,e_x,e_y,distance,angle";

TrajectoryCsvWriter::TrajectoryCsvWriter(const Scene& scene, const std::string& path)
    : names_(RobotNames(scene)),
      follows_(FollowedIndices(scene)),
      file_(path, kTrajectoryCsvHeader, 1 + kSampleFields * scene.robots.size(),
            [this](const double* sample, std::string* text) { FormatSample(sample, text); }) {}

bool TrajectoryCsvWriter::Record(double t, const RobotStates& states,
                                 const ControlOutput& control) {
  double* sample = file_.NextSample();
  *sample++ = t;
  for (int i = 0; i < states.size(); ++i) {
    const double values[kSampleFields] = {states.x[i],
                                          states.y[i],
                                          states.v[i],
                                          states.theta[i],
                                          control.commands.v_cmd[i],
                                          control.commands.theta_cmd[i],
                                          control.x_ref[i],
                                          control.y_ref[i]};
    sample = std::copy(values, values + kSampleFields, sample);
  }
  return file_.Commit();
}

void TrajectoryCsvWriter::FormatSample(const double* block, std::string* text) const {
  const auto add = [text](double value) {
    *text += ',';
    AppendNumber(value, text);
  };
  const double t = block[0];
  const double* sample = block + 1;
  for (size_t i = 0; i < names_.size(); ++i) {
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
    double distance, angle;
    MeasuredFormation(x, y, followed[0], followed[1], followed[3], &distance, &angle);
    add(distance);
    add(angle);
    *text += '\n';
  }
}

TrajectoryColumns::TrajectoryColumns(const Scene& scene) : follows(FollowedIndices(scene)) {
  // Room for the whole run at once, so that recording never moves the columns.
  const size_t rows = static_cast<size_t>(StepCount(scene.time) / LogStride(scene.time) + 1) *
                      scene.robots.size();
  t.reserve(rows), robot.reserve(rows);
  for (std::vector<double>* column :
       {&x, &y, &v, &theta, &v_cmd, &theta_cmd, &x_ref, &y_ref, &e_x, &e_y, &distance, &angle}) {
    column->reserve(rows);
  }
}

bool TrajectoryColumns::Record(double time, const RobotStates& states,
                               const ControlOutput& control) {
  for (int i = 0; i < states.size(); ++i) {
    t.push_back(time);
    robot.push_back(i);
    x.push_back(states.x[i]);
    y.push_back(states.y[i]);
    v.push_back(states.v[i]);
    theta.push_back(states.theta[i]);
    v_cmd.push_back(control.commands.v_cmd[i]);
    theta_cmd.push_back(control.commands.theta_cmd[i]);
    x_ref.push_back(control.x_ref[i]);
    y_ref.push_back(control.y_ref[i]);
    e_x.push_back(states.x[i] - control.x_ref[i]);
    e_y.push_back(states.y[i] - control.y_ref[i]);
    double d = std::nan(""), a = std::nan("");
    if (const int l = follows[static_cast<size_t>(i)]; l >= 0) {
      MeasuredFormation(states.x[i], states.y[i], states.x[l], states.y[l], states.theta[l], &d,
                        &a);
    }
    distance.push_back(d);
    angle.push_back(a);
  }
  return true;
}

const char kPerceivedCsvHeader[] = "t,robot,x,y,v,theta,heading_rate,x_ref,y_ref,message_age";

PerceivedCsvWriter::PerceivedCsvWriter(const Scene& scene, const std::string& path)
    : names_(RobotNames(scene)),
      follows_(FollowedIndices(scene)),
      file_(path, kPerceivedCsvHeader, 1 + kPerceivedFields * scene.robots.size(),
            [this](const double* sample, std::string* text) { FormatSample(sample, text); }) {}

bool PerceivedCsvWriter::Record(double t, const RobotStates& /*states*/,
                                const ControlOutput& control) {
  const RobotStates& measured = control.perceived.measured;
  const Perception& perceived = control.perceived;
  double* sample = file_.NextSample();
  *sample++ = t;
  for (int i = 0; i < measured.size(); ++i) {
    const double values[kPerceivedFields] = {
        measured.x[i],           measured.y[i],      measured.v[i],      measured.theta[i],
        control.heading_rate[i], perceived.x_ref[i], perceived.y_ref[i], control.followed.age[i]};
    sample = std::copy(values, values + kPerceivedFields, sample);
  }
  return file_.Commit();
}

void PerceivedCsvWriter::FormatSample(const double* block, std::string* text) const {
  const double t = block[0];
  for (size_t i = 0; i < names_.size(); ++i) {
    const double* value = block + 1 + kPerceivedFields * i;
    AppendNumber(t, text);
    *text += ',';
    *text += names_[i];
    const size_t fields = follows_[i] < 0 ? kPerceivedFields - 1 : kPerceivedFields;
    for (size_t field = 0; field < fields; ++field) {
      *text += ',';
      AppendNumber(value[field], text);
    }
    *text += follows_[i] < 0 ? ",\n" : "\n";
  }
}

}  // namespace formation
