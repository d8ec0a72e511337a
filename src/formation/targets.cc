#include "formation/targets.h"

#include <cmath>
#include <limits>

#include "common/error.h"
#include "common/fast_math.h"
#include "common/independent_iterations.h"
#include "common/lanes.h"

namespace formation {
namespace {

// The slot target, inlined into the loops below so that they vectorise (branch-free,
// fast_math instead of libm calls).
[[gnu::always_inline]] inline TrackingTarget Slot(const FollowedRobot& followed, double slot_x,
                                                  double slot_y) {
  double s, c;
  SinCos(followed.theta, &s, &c);
  // R(θ_ℓ) q and J R(θ_ℓ) q.
  const double rq_x = c * slot_x - s * slot_y;
  const double rq_y = s * slot_x + c * slot_y;
  const double w = followed.heading_rate;
  const double v_w = followed.v * w;
  TrackingTarget target;
  target.x = followed.x + rq_x;
  target.y = followed.y + rq_y;
  target.vx = followed.v * c - w * rq_y;
  target.vy = followed.v * s + w * rq_x;
  target.ax = c * followed.v_dot - s * v_w - w * w * rq_x;
  target.ay = s * followed.v_dot + c * v_w - w * w * rq_y;
  return target;
}

// What follower i received from the robot it follows, as one struct.
[[gnu::always_inline]] inline FollowedRobot Received(const FollowedStates& f, int i) {
  FollowedRobot followed;
  followed.x = f.x[i];
  followed.y = f.y[i];
  followed.v = f.v[i];
  followed.theta = f.theta[i];
  followed.v_dot = f.v_dot[i];
  followed.heading_rate = f.heading_rate[i];
  return followed;
}

// The slot of a follower whose shape changes: Slot() of q plus the terms of q̇ and q̈,
// R(θ_ℓ) q̇ in ṗ_d and 2 θ̇_ℓ R(θ_ℓ) J q̇ + R(θ_ℓ) q̈ in p̈_d.
TrackingTarget MovingSlot(const FollowedRobot& followed, const SlotMotion& slot) {
  TrackingTarget target = Slot(followed, slot.x, slot.y);
  double s, c;
  SinCos(followed.theta, &s, &c);
  const double rqd_x = c * slot.vx - s * slot.vy;
  const double rqd_y = s * slot.vx + c * slot.vy;
  const double rqdd_x = c * slot.ax - s * slot.ay;
  const double rqdd_y = s * slot.ax + c * slot.ay;
  const double w = followed.heading_rate;
  target.vx += rqd_x;
  target.vy += rqd_y;
  target.ax += -2.0 * w * rqd_y + rqdd_x;
  target.ay += 2.0 * w * rqd_x + rqdd_y;
  return target;
}

// Writes robot i's target into *out.
[[gnu::always_inline]] inline void Store(int i, const TrackingTarget& target, ControlOutput* out) {
  SlotTargets& targets = out->targets;
  targets.vx[i] = target.vx, targets.vy[i] = target.vy;
  targets.ax[i] = target.ax, targets.ay[i] = target.ay;
  out->x_ref[i] = target.x, out->y_ref[i] = target.y;
}

// Central-difference step for q̇ and q̈, as for the leader's path (core/reference_path.cc).
constexpr double kSlotDifferenceStep = 5e-4;  // [s]

}  // namespace

SlotShape::SlotShape(double d0, double phi0, const std::string& distance, const std::string& angle)
    : d0_(d0), phi0_(phi0) {
  if (!distance.empty()) distance_.emplace(distance, "distance");
  if (!angle.empty()) angle_.emplace(angle, "angle");
}

void SlotShape::Position(double t, double* qx, double* qy) const {
  const double d = distance_ ? distance_->Evaluate(t) : d0_;
  const double phi = angle_ ? angle_->Evaluate(t) : phi0_;
  *qx = -d * std::cos(phi);
  *qy = -d * std::sin(phi);
}

SlotMotion SlotShape::At(double t, SlotValues* values) const {
  const double h = kSlotDifferenceStep;
  const auto d = [&](double time) { return distance_ ? distance_->Evaluate(time) : d0_; };
  const auto phi = [&](double time) { return angle_ ? angle_->Evaluate(time) : phi0_; };
  const double d0 = d(t), dm = d(t - h), dp = d(t + h);
  const double phi0 = phi(t), phim = phi(t - h), phip = phi(t + h);
  const double x0 = -d0 * std::cos(phi0), y0 = -d0 * std::sin(phi0);
  const double xm = -dm * std::cos(phim), ym = -dm * std::sin(phim);
  const double xp = -dp * std::cos(phip), yp = -dp * std::sin(phip);
  if (values != nullptr) {
    values->distance = d0, values->angle = phi0;
    values->distance_rate = (dp - dm) / (2.0 * h), values->angle_rate = (phip - phim) / (2.0 * h);
  }
  SlotMotion slot;
  slot.x = x0, slot.y = y0;
  slot.vx = (xp - xm) / (2.0 * h), slot.vy = (yp - ym) / (2.0 * h);
  slot.ax = (xp - 2.0 * x0 + xm) / (h * h), slot.ay = (yp - 2.0 * y0 + ym) / (h * h);
  return slot;
}

TrackingTarget SlotTarget(const FollowedRobot& followed, const SlotMotion& slot) {
  return MovingSlot(followed, slot);
}

FormationTargets::FormationTargets(const Scene& scene) : path_(scene) {
  const int count = static_cast<int>(scene.robots.size());
  follows_.assign(count, -1);
  slot_x_.assign(count, 0.0);
  slot_y_.assign(count, 0.0);
  distance_.assign(count, std::numeric_limits<double>::quiet_NaN());
  angle_.assign(count, std::numeric_limits<double>::quiet_NaN());
  for (int i = 0; i < count; ++i) {
    const RobotSpec& robot = scene.robots[i];
    // Scene keeps robots in dependency order, so a level starts where the level number grows.
    if (i == 0 || robot.level != scene.robots[i - 1].level) levels_.push_back({i, i});
    ++levels_.back().end;
    FORMATION_DEMAND(robot.level == static_cast<int>(levels_.size()) - 1);
    if (i == 0) continue;
    follows_[i] = robot.follows_index;
    FORMATION_DEMAND(follows_[i] < levels_.back().begin);
    distance_[i] = robot.distance, angle_[i] = robot.angle;
    slot_x_[i] = -robot.distance * std::cos(robot.angle);
    slot_y_[i] = -robot.distance * std::sin(robot.angle);
    if (!robot.distance_expression.empty() || !robot.angle_expression.empty()) {
      moving_.emplace_back(i, SlotShape(robot.distance, robot.angle, robot.distance_expression,
                                        robot.angle_expression));
    }
  }
  FORMATION_DEMAND(levels_[0].begin == 0 && levels_[0].end == 1);
  for (const LevelRange& range : levels_) {
    size_t begin = 0;
    while (begin < moving_.size() && moving_[begin].first < range.begin) ++begin;
    size_t end = begin;
    while (end < moving_.size() && moving_[end].first < range.end) ++end;
    moving_of_level_.emplace_back(begin, end);
  }
}

void FormationTargets::TrueReferences(double t, const RobotStates& truth,
                                      ControlOutput* out) const {
  const int* follows = follows_.data();
  const double* x = truth.x.data();
  const double* y = truth.y.data();
  const double* theta = truth.theta.data();
  double* x_ref = out->x_ref.data();
  double* y_ref = out->y_ref.data();
  const int count = static_cast<int>(follows_.size());
  // Follower i's slot q placed from the true pose of the robot it follows.
  const auto place = [&](int i, double qx, double qy) {
    const int l = follows[i];
    FollowedRobot followed;
    followed.x = x[l];
    followed.y = y[l];
    followed.theta = theta[l];
    const TrackingTarget target = Slot(followed, qx, qy);
    x_ref[i] = target.x;
    y_ref[i] = target.y;
  };
  // Every follower from its fixed slot, in one loop that vectorises, then the followers
  // whose shape changes again from q(t).
  WithWidestLanes([&] {
    FORMATION_INDEPENDENT_ITERATIONS
    for (int i = 1; i < count; ++i) place(i, slot_x_[i], slot_y_[i]);
  });
  for (const auto& [i, shape] : moving_) {
    double qx, qy;
    shape.Position(t, &qx, &qy);
    place(i, qx, qy);
  }
  const TrackingTarget leader = path_.At(t);
  x_ref[0] = leader.x, y_ref[0] = leader.y;
}

void FormationTargets::Start(ControlOutput* out) const {
  SlotTargets& targets = out->targets;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (size_t i = 0; i < follows_.size(); ++i) {
    targets.distance[i] = distance_[i], targets.angle[i] = angle_[i];
    targets.distance_rate[i] = i == 0 ? nan : 0.0, targets.angle_rate[i] = i == 0 ? nan : 0.0;
  }
  // The leader follows no one: a law that reads what it "received" gets NaN, not the origin.
  FollowedStates& f = out->followed;
  for (std::vector<double>* field :
       {&f.x, &f.y, &f.v, &f.theta, &f.v_cmd, &f.theta_cmd, &f.v_dot, &f.heading_rate}) {
    (*field)[0] = nan;
  }
}

void FormationTargets::Compute(int level, int begin, int end, double t,
                               ControlOutput* out) const {
  if (level == 0) {
    Store(0, path_.At(t), out);
    return;
  }
  const FollowedStates& f = out->followed;
  // Each follower writes only its own elements of these distinct arrays.
  WithWidestLanes([&] {
    FORMATION_INDEPENDENT_ITERATIONS
    for (int i = begin; i < end; ++i) Store(i, Slot(Received(f, i), slot_x_[i], slot_y_[i]), out);
  });
  // Followers whose shape changes: the same with q(t), q̇ and q̈.
  for (size_t m = moving_of_level_[level].first; m < moving_of_level_[level].second; ++m) {
    const int i = moving_[m].first;
    if (i < begin || i >= end) continue;
    SlotValues values;
    Store(i, MovingSlot(Received(f, i), moving_[m].second.At(t, &values)), out);
    SlotTargets& targets = out->targets;
    targets.distance[i] = values.distance, targets.angle[i] = values.angle;
    targets.distance_rate[i] = values.distance_rate, targets.angle_rate[i] = values.angle_rate;
  }
}

}  // namespace formation
