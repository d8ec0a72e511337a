#include "plant/disturbance.h"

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
      groups_.push_back({Expression(robot.disturbance.v, robot.key_path + ".disturbance.v"),
                         Expression(robot.disturbance.theta,
                                    robot.key_path + ".disturbance.theta")});
    }
    group_of_.push_back(group);
  }
}

void DisturbanceTable::Evaluate(double t, std::vector<DisturbanceValue>* values) const {
  values->resize(groups_.size());
  for (size_t g = 0; g < groups_.size(); ++g) {
    (*values)[g] = {groups_[g].v.Evaluate(t), groups_[g].theta.Evaluate(t)};
  }
}

}  // namespace formation
