#include "plant/ideal_plant.h"

#include "common/error.h"
#include "common/fast_math.h"
#include "common/independent_iterations.h"
#include "common/lanes.h"
#include "common/number_format.h"
#include "core/obstacles.h"

namespace formation {
namespace {

// Robots per part when Advance is spread over threads (~40 ns per robot and step).
constexpr int kRobotsPerPart = 1024;

}  // namespace

IdealPlant::IdealPlant(const Scene& scene, std::vector<double> footprint_radius)
    : disturbances_(scene),
      obstacles_(scene.obstacles),
      footprint_radius_(std::move(footprint_radius)),
      dt_(scene.time.dt) {
  const int count = static_cast<int>(scene.robots.size());
  start_.Resize(count);
  for (int i = 0; i < count; ++i) {
    const RobotSpec& robot = scene.robots[i];
    start_.x[i] = robot.start.x;
    start_.y[i] = robot.start.y;
    start_.v[i] = robot.start.v;
    start_.theta[i] = robot.start.theta;
    lambda_v_.push_back(robot.lag.lambda_v);
    lambda_theta_.push_back(robot.lag.lambda_theta);
    group_.push_back(disturbances_.group_of(i));
    names_.push_back(robot.name);
  }
  if (!obstacles_.empty()) {
    FORMATION_DEMAND(footprint_radius_.size() == scene.robots.size());
    CheckStartsClearOfObstacles(scene, footprint_radius_);
  }
  for (std::vector<double>* w : {&wv_start_, &wv_mid_, &wv_end_, &wt_start_, &wt_mid_, &wt_end_}) {
    w->assign(count, 0.0);
  }
  Reset();
}

void IdealPlant::Reset() {
  states_ = start_;
  overlap_steps_.assign(names_.size(), 0);
  first_overlap_time_.assign(names_.size(), -1.0);
}

void IdealPlant::RecordOverlaps(double t) {
  for (size_t i = 0; i < names_.size(); ++i) {
    if (OverlappedObstacle(obstacles_, states_.x[i], states_.y[i], footprint_radius_[i]) < 0) {
      continue;
    }
    ++overlap_steps_[i];
    if (first_overlap_time_[i] < 0) first_overlap_time_[i] = t;
  }
}

std::vector<PlantRobotFacts> IdealPlant::RobotFacts() const {
  if (obstacles_.empty()) return {};
  std::vector<PlantRobotFacts> facts(names_.size());
  for (size_t i = 0; i < names_.size(); ++i) {
    facts[i].obstacle_overlap_time = static_cast<double>(overlap_steps_[i]) * dt_;
    facts[i].first_obstacle_time = first_overlap_time_[i];
  }
  return facts;
}

std::string IdealPlant::ReportJson() const {
  if (obstacles_.empty()) return "{}";
  std::string json = "{\"obstacle_overlap\": [";
  for (size_t i = 0; i < names_.size(); ++i) {
    json += std::string(i ? ",\n      " : "\n      ") + "{\"name\": " + JsonString(names_[i]) +
            ", \"footprint_radius\": " + FormatNumber(footprint_radius_[i]) +
            ", \"time\": " + FormatNumber(static_cast<double>(overlap_steps_[i]) * dt_) +
            ", \"first_time\": " +
            (first_overlap_time_[i] < 0 ? "null" : FormatNumber(first_overlap_time_[i])) + "}";
  }
  return json + "]}";
}

std::vector<std::string> IdealPlant::RunWarnings() const {
  std::vector<std::string> warnings;
  for (size_t i = 0; i < names_.size(); ++i) {
    if (obstacles_.empty() || overlap_steps_[i] == 0) continue;
    warnings.push_back("robot " + names_[i] + ": its footprint overlapped an obstacle for " +
                       FormatNumber(static_cast<double>(overlap_steps_[i]) * dt_) +
                       " s (first at t = " + FormatNumber(first_overlap_time_[i]) +
                       " s); the ideal model has no bodies and drives through obstacles");
  }
  return warnings;
}

void IdealPlant::BeginInstant(double t) {
  instant_ = t;
  instant_disturbances_ = disturbances_.At(t);
}

void IdealPlant::MeasureHeadingRates(int begin, int end, const Commands& commands, double t,
                                     std::vector<double>* rates) {
  // Without BeginInstant (one caller, one thread), from the table itself.
  const std::vector<DisturbanceValue>& w =
      t == instant_ ? instant_disturbances_ : disturbances_.At(t);
  for (int i = begin; i < end; ++i) {
    (*rates)[i] =
        lambda_theta_[i] * (commands.theta_cmd[i] - states_.theta[i]) + w[group_[i]].theta;
  }
}

void IdealPlant::Advance(const Commands& commands, double t, double dt) {
  // Disturbances at the stage times, spread to one value per robot so that the RK4 loop below
  // reads only contiguous arrays and vectorises.
  const int count = states_.size();
  const double stage_time[3] = {t, t + 0.5 * dt, t + dt};
  for (int stage = 0; stage < 3; ++stage)
    stage_disturbances_[stage] = disturbances_.At(stage_time[stage]);
  // Robots in parts on the workers: each reads and writes only its own elements.
  ForEachPart(workers_, 0, count, kRobotsPerPart,
              [&](int begin, int end) { AdvanceRobots(begin, end, commands, dt); });
  if (!obstacles_.empty()) RecordOverlaps(t + dt);
}

void IdealPlant::AdvanceRobots(int begin, int end, const Commands& commands, double dt) {
  double* const wv[3] = {wv_start_.data(), wv_mid_.data(), wv_end_.data()};
  double* const wt[3] = {wt_start_.data(), wt_mid_.data(), wt_end_.data()};
  for (int stage = 0; stage < 3; ++stage) {
    const std::vector<DisturbanceValue>& w = stage_disturbances_[stage];
    for (int i = begin; i < end; ++i)
      wv[stage][i] = w[group_[i]].v, wt[stage][i] = w[group_[i]].theta;
  }
  double* x_out = states_.x.data();
  double* y_out = states_.y.data();
  double* v_out = states_.v.data();
  double* theta_out = states_.theta.data();
  const double half_dt = 0.5 * dt, sixth_dt = dt / 6.0;
  // Each robot reads and writes only its own elements of these distinct arrays.
  WithWidestLanes([&] {
    FORMATION_INDEPENDENT_ITERATIONS
    for (int i = begin; i < end; ++i) {
      const double lv = lambda_v_[i], lt = lambda_theta_[i];
      const double vc = commands.v_cmd[i], tc = commands.theta_cmd[i];
      const double x = x_out[i], y = y_out[i], v = v_out[i], th = theta_out[i];
      double s, c;
      // Stage 1 at t.
      SinCos(th, &s, &c);
      const double k1x = v * c, k1y = v * s;
      const double k1v = lv * (vc - v) + wv_start_[i], k1t = lt * (tc - th) + wt_start_[i];
      // Stage 2 at t + dt/2.
      const double v2 = v + half_dt * k1v, th2 = th + half_dt * k1t;
      SinCos(th2, &s, &c);
      const double k2x = v2 * c, k2y = v2 * s;
      const double k2v = lv * (vc - v2) + wv_mid_[i], k2t = lt * (tc - th2) + wt_mid_[i];
      // Stage 3 at t + dt/2.
      const double v3 = v + half_dt * k2v, th3 = th + half_dt * k2t;
      SinCos(th3, &s, &c);
      const double k3x = v3 * c, k3y = v3 * s;
      const double k3v = lv * (vc - v3) + wv_mid_[i], k3t = lt * (tc - th3) + wt_mid_[i];
      // Stage 4 at t + dt.
      const double v4 = v + dt * k3v, th4 = th + dt * k3t;
      SinCos(th4, &s, &c);
      const double k4x = v4 * c, k4y = v4 * s;
      const double k4v = lv * (vc - v4) + wv_end_[i], k4t = lt * (tc - th4) + wt_end_[i];
      x_out[i] = x + sixth_dt * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
      y_out[i] = y + sixth_dt * (k1y + 2.0 * k2y + 2.0 * k3y + k4y);
      v_out[i] = v + sixth_dt * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
      theta_out[i] = th + sixth_dt * (k1t + 2.0 * k2t + 2.0 * k3t + k4t);
    }
  });
}

}  // namespace formation
