#pragma once
// The communicate stage of the step loop: what each follower has received from the robot it
// follows when it computes its command. Every robot broadcasts, after computing its command,
// its state as it measured it, that command and its measured heading rate; a follower derives
// V̇ = λv (Vc − V) of the robot it follows from the message (NOTES.md). Links are ideal today
// (every message arrives at once, none is lost); delays, periods and losses go here.

#include <vector>

#include "core/control_output.h"
#include "core/robot_state.h"
#include "formation/sliding_mode.h"
#include "scene/scene.h"

namespace formation {

class Links {
 public:
  explicit Links(const Scene& scene);

  /// Fills *received for the followers [range.begin, range.end) at the current instant from
  /// what the robots they follow broadcast: `sent` (their measured states), `commands` and
  /// `heading_rates` (indexed by robot).
  void Deliver(LevelRange range, const RobotStates& sent, const Commands& commands,
               const std::vector<double>& heading_rates, FollowedStates* received) const;

 private:
  std::vector<int> follows_;      // −1 for the leader
  std::vector<double> lambda_v_;  // the sender's λv, for V̇ from its message
};

}  // namespace formation
