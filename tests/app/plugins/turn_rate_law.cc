// A turn-rate plug-in: stands still and turns at its key `rate`, so that the seam's
// θc = θ + ω_c/λθ can be checked from the trajectory.
#include <formation/law_api.h>

namespace {

class Spin : public formation::Law {
 public:
  explicit Spin(const std::vector<formation::LawRobot>& robots) {
    for (const formation::LawRobot& robot : robots) {
      if (static_cast<size_t>(robot.index) >= rate_.size()) rate_.resize(robot.index + 1);
      rate_[static_cast<size_t>(robot.index)] = robot.params[0];
    }
  }
  void Compute(const formation::LawInputs& /*in*/, const int* robots, int count,
               double* /*memory*/, const formation::LawOutputs& out) const override {
    for (int r = 0; r < count; ++r) {
      out.v_cmd[robots[r]] = 0.0;
      out.turn_rate_cmd[robots[r]] = rate_[static_cast<size_t>(robots[r])];
    }
  }

 private:
  std::vector<double> rate_;
};

}  // namespace

FORMATION_REGISTER_TURN_RATE_LAW(Spin, "spin", "stands still, turning at `rate`",
                                 {{"rate", 0.5, -10.0, 10.0, true, "rad/s", "its turn rate"}})
