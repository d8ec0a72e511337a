#include "sim/links.h"

#include <algorithm>
#include <cmath>

namespace formation {

Links::Links(const Scene& scene) : dt_(scene.time.dt) {
  for (const RobotSpec& robot : scene.robots) {
    follows_.push_back(robot.follows.empty() ? -1 : robot.follows_index);
    lambda_v_.push_back(robot.lag.lambda_v);
    const LinkParams& link = robot.link;
    period_steps_.push_back(link.period > 0.0 ? std::lround(link.period / dt_) : 1);
    // Usable from the first t_k ≥ t_j + delay; the slack keeps a delay of exactly n·dt at n.
    delay_steps_.push_back(static_cast<long>(std::ceil(link.delay / dt_ - 1e-9)));
    loss_.push_back(link.loss);
    seed_.push_back(link.seed);
    if (!robot.follows.empty() && !link.ideal()) ideal_ = false;
  }
}

std::vector<LinkState> Links::InitialState() const {
  std::vector<LinkState> links(follows_.size());
  for (size_t i = 0; i < links.size(); ++i) {
    // One stream per link: the follower's index within the seed.
    links[i].random = SeededRandom(static_cast<std::uint64_t>(seed_[i]), i);
  }
  return links;
}

void Links::Deliver(LevelRange range, long k, const RobotStates& sent, const Commands& commands,
                    const std::vector<double>& heading_rates, std::vector<LinkState>* links,
                    FollowedStates* received) const {
  if (ideal_) {
    // Gathered into contiguous arrays, so that the controller's follower loop vectorises.
    for (int i = range.begin; i < range.end; ++i) {
      const int l = follows_[i];
      received->x[i] = sent.x[l];
      received->y[i] = sent.y[l];
      received->v[i] = sent.v[l];
      received->theta[i] = sent.theta[l];
      received->v_cmd[i] = commands.v_cmd[l];
      received->theta_cmd[i] = commands.theta_cmd[l];
      received->v_dot[i] = lambda_v_[l] * (commands.v_cmd[l] - sent.v[l]);
      received->heading_rate[i] = heading_rates[l];
    }
    return;
  }
  for (int i = range.begin; i < range.end; ++i) {
    const int l = follows_[i];
    LinkState& link = (*links)[i];
    if (k % period_steps_[i] == 0) {
      const LinkMessage message{k,
                                sent.x[l],
                                sent.y[l],
                                sent.v[l],
                                sent.theta[l],
                                commands.v_cmd[l],
                                commands.theta_cmd[l],
                                heading_rates[l]};
      ++link.sent;
      if (k == 0) {
        // What a follower starts from, whatever the link does later.
        link.held = message;
        ++link.delivered;
      } else if (loss_[i] > 0.0 && link.random.Uniform() < loss_[i]) {
        ++link.lost;
      } else {
        link.in_flight.emplace_back(k + delay_steps_[i], message);
      }
    }
    while (!link.in_flight.empty() && link.in_flight.front().first <= k) {
      link.held = link.in_flight.front().second;
      link.in_flight.pop_front();
      ++link.delivered;
    }
    const LinkMessage& m = link.held;
    const long age_steps = k - m.sent_step;
    link.max_age_steps = std::max(link.max_age_steps, age_steps);
    received->age[i] = static_cast<double>(age_steps) * dt_;
    received->x[i] = m.x;
    received->y[i] = m.y;
    received->v[i] = m.v;
    received->theta[i] = m.theta;
    received->v_cmd[i] = m.v_cmd;
    received->theta_cmd[i] = m.theta_cmd;
    received->v_dot[i] = lambda_v_[l] * (m.v_cmd - m.v);
    received->heading_rate[i] = m.heading_rate;
  }
}

std::vector<LinkReport> Links::Report(const Scene& scene,
                                      const std::vector<LinkState>& links) const {
  std::vector<LinkReport> reports;
  if (ideal_) return reports;
  for (size_t i = 0; i < links.size(); ++i) {
    if (follows_[i] < 0) continue;
    LinkReport report;
    report.from = scene.robots[static_cast<size_t>(follows_[i])].name;
    report.to = scene.robots[i].name;
    report.sent = links[i].sent;
    report.delivered = links[i].delivered;
    report.lost = links[i].lost;
    report.max_age = static_cast<double>(links[i].max_age_steps) * dt_;
    reports.push_back(report);
  }
  return reports;
}

}  // namespace formation
