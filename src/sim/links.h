#pragma once
// The communicate stage of the step loop: what each follower has received from the robot it
// follows when it computes its command (scenes/README.md "communication").
//
// Each robot broadcasts on the link to each of its followers, at control instants t_j that
// are multiples of the link's period, a message taken after it computed its command at t_j:
// its state as it measured it (x, y, V, θ), that command (Vc, θc) and its measured heading
// rate. The message is usable from the first control instant t_k ≥ t_j + delay, or lost with
// probability `loss` (drawn from the link's own seeded stream). At t_k the follower uses the
// newest usable message (zero-order hold); before the first one arrives, the message sent at
// t = 0. It derives V̇ = λv (Vc − V) of the robot it follows from the message (NOTES.md). With
// the ideal link (period dt, no delay, no loss) that is the same-instant state of today.

#include <deque>
#include <string>
#include <vector>

#include "common/random.h"
#include "core/control_output.h"
#include "core/robot_state.h"
#include "formation/targets.h"  // LevelRange
#include "scene/scene.h"

namespace formation {

/// One broadcast.
struct LinkMessage {
  long sent_step = 0;  ///< k of t_k when it was sent
  double x = 0.0, y = 0.0, v = 0.0, theta = 0.0;
  double v_cmd = 0.0, theta_cmd = 0.0, heading_rate = 0.0;
};

/// What a link holds during a run: messages in flight, the one in use, and its counts.
struct LinkState {
  std::deque<std::pair<long, LinkMessage>> in_flight;  ///< (usable from step, message)
  LinkMessage held;                                    ///< the newest usable message
  SeededRandom random{1, 0};
  long sent = 0;
  long delivered = 0;
  long lost = 0;
  long max_age_steps = 0;  ///< the oldest message used, in control periods
};

/// Per link (indexed by the follower): messages sent, delivered and lost, the largest age used.
struct LinkReport {
  std::string from, to;
  long sent = 0, delivered = 0, lost = 0;
  double max_age = 0.0;  ///< [s]
};

class Links {
 public:
  explicit Links(const Scene& scene);

  /// True when every link is ideal: Deliver then copies the same-instant broadcast.
  bool ideal() const { return ideal_; }
  /// The state of every link at t = 0 (indexed by robot; the leader's is unused).
  std::vector<LinkState> InitialState() const;

  /// Fills *received for the followers [range.begin, range.end) at step k from what the robots
  /// they follow broadcast at this instant (`sent`: their measured states, `commands`,
  /// `heading_rates`, indexed by robot) and what is in flight on their links.
  void Deliver(LevelRange range, long k, const RobotStates& sent, const Commands& commands,
               const std::vector<double>& heading_rates, std::vector<LinkState>* links,
               FollowedStates* received) const;

  /// The counts of every follower's link, for summary.json.
  std::vector<LinkReport> Report(const Scene& scene, const std::vector<LinkState>& links) const;

 private:
  std::vector<int> follows_;      // −1 for the leader
  std::vector<double> lambda_v_;  // the sender's λv, for V̇ from its message
  std::vector<long> period_steps_, delay_steps_;
  std::vector<double> loss_;
  std::vector<double> seed_;
  double dt_ = 0.0;
  bool ideal_ = true;
};

}  // namespace formation
