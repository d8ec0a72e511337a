// A plug-in law that holds every robot's command until t = 0.5 s and then throws: the run must
// end with status error, its message and the log so far (tests/app/plugin_test.cc). Built twice,
// as two libraries that give one law name, which must be refused.

#include <formation/law_api.h>

#include <stdexcept>
#include <vector>

namespace {

class Throwing : public formation::Law {
 public:
  explicit Throwing(const std::vector<formation::LawRobot>&) {}
  void Compute(const formation::LawInputs& in, const int* robots, int count, double*,
               const formation::LawOutputs& out) const override {
    if (in.t >= 0.5) throw std::runtime_error("the plug-in gave up");
    for (int r = 0; r < count; ++r) {
      out.v_cmd[robots[r]] = in.v[robots[r]];
      out.theta_cmd[robots[r]] = in.theta[robots[r]];
    }
  }
};

}  // namespace

FORMATION_REGISTER_LAW(Throwing, "throwing", "throws at t = 0.5 s (a test)", {})
