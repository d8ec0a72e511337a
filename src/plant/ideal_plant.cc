#include "plant/ideal_plant.h"

#include <cmath>

namespace formation {

IdealPlant::IdealPlant(const Scene& scene) : disturbances_(scene) {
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
  }
  Reset();
}

void IdealPlant::Reset() { states_ = start_; }

void IdealPlant::MeasureHeadingRates(const std::vector<int>& robots, const Commands& commands,
                                     double t, std::vector<double>* rates) const {
  std::vector<DisturbanceValue> w;
  disturbances_.Evaluate(t, &w);
  for (int i : robots) {
    (*rates)[i] = lambda_theta_[i] * (commands.theta_cmd[i] - states_.theta[i]) + w[group_[i]].theta;
  }
}

void IdealPlant::Advance(const Commands& commands, double t, double dt) {
  disturbances_.Evaluate(t, &w_start_);
  disturbances_.Evaluate(t + 0.5 * dt, &w_mid_);
  disturbances_.Evaluate(t + dt, &w_end_);
  const int count = states_.size();
  for (int i = 0; i < count; ++i) {
    const double lv = lambda_v_[i], lt = lambda_theta_[i];
    const double vc = commands.v_cmd[i], tc = commands.theta_cmd[i];
    const DisturbanceValue& w0 = w_start_[group_[i]];
    const DisturbanceValue& w1 = w_mid_[group_[i]];
    const DisturbanceValue& w2 = w_end_[group_[i]];
    const double x = states_.x[i], y = states_.y[i], v = states_.v[i], th = states_.theta[i];
    // Stage 1 at t.
    const double k1x = v * std::cos(th), k1y = v * std::sin(th);
    const double k1v = lv * (vc - v) + w0.v, k1t = lt * (tc - th) + w0.theta;
    // Stage 2 at t + dt/2.
    const double v2 = v + 0.5 * dt * k1v, th2 = th + 0.5 * dt * k1t;
    const double k2x = v2 * std::cos(th2), k2y = v2 * std::sin(th2);
    const double k2v = lv * (vc - v2) + w1.v, k2t = lt * (tc - th2) + w1.theta;
    // Stage 3 at t + dt/2.
    const double v3 = v + 0.5 * dt * k2v, th3 = th + 0.5 * dt * k2t;
    const double k3x = v3 * std::cos(th3), k3y = v3 * std::sin(th3);
    const double k3v = lv * (vc - v3) + w1.v, k3t = lt * (tc - th3) + w1.theta;
    // Stage 4 at t + dt.
    const double v4 = v + dt * k3v, th4 = th + dt * k3t;
    const double k4x = v4 * std::cos(th4), k4y = v4 * std::sin(th4);
    const double k4v = lv * (vc - v4) + w2.v, k4t = lt * (tc - th4) + w2.theta;
    const double sixth = dt / 6.0;
    states_.x[i] = x + sixth * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    states_.y[i] = y + sixth * (k1y + 2.0 * k2y + 2.0 * k3y + k4y);
    states_.v[i] = v + sixth * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    states_.theta[i] = th + sixth * (k1t + 2.0 * k2t + 2.0 * k3t + k4t);
  }
}

}  // namespace formation
