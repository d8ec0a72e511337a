#include "core/disturbance.h"

namespace formation {

DisturbanceTable::DisturbanceTable(const Scene& scene) {
  std::vector<const DisturbanceSpec*> specs;
  for (const RobotSpec& robot : scene.robots) {
    int group = -1;
    for (size_t g = 0; g < specs.size(); ++g) {
      if (specs[g]->v == robot.disturbance.v && specs[g]->theta == robot.disturbance.theta) {
        group = static_cast<int>(g);
      }
    }
    if (group < 0) {
      group = static_cast<int>(specs.size());
      specs.push_back(&robot.disturbance);
      groups_.push_back(
          {Expression(robot.disturbance.v, robot.key_path + ".disturbance.v"),
           Expression(robot.disturbance.theta, robot.key_path + ".disturbance.theta")});
    }
    group_of_.push_back(group);
  }
}

const std::vector<DisturbanceValue>& DisturbanceTable::At(double t) {
  for (const Remembered& entry : remembered_) {
    if (entry.valid && entry.t == t) return entry.values;
  }
  Remembered& entry = remembered_[next_slot_];
  next_slot_ = (next_slot_ + 1) % kRemembered;
  entry.t = t;
  entry.valid = true;
  entry.values.resize(groups_.size());
  for (size_t g = 0; g < groups_.size(); ++g) {
    entry.values[g] = {groups_[g].v.Evaluate(t), groups_[g].theta.Evaluate(t)};
  }
  return entry.values;
}

}  // namespace formation
