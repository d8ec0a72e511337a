// A plug-in law that throws an int, not a std::exception, at t = 0.5 s: the seam must turn it
// into the run's error, status error and logs kept, not end the process
// (tests/app/plugin_test.cc).

#include <formation/law_api.h>

#include <vector>

namespace {

class ThrowsAnInt : public formation::Law {
 public:
  explicit ThrowsAnInt(const std::vector<formation::LawRobot>&) {}
  void Compute(const formation::LawInputs& in, const int* robots, int count, double*,
               const formation::LawOutputs& out) const override {
    if (in.t >= 0.5) throw 42;
    for (int r = 0; r < count; ++r) {
      out.v_cmd[robots[r]] = in.v[robots[r]];
      out.theta_cmd[robots[r]] = in.theta[robots[r]];
    }
  }
};

}  // namespace

FORMATION_REGISTER_LAW(ThrowsAnInt, "throws_an_int", "throws 42 at t = 0.5 s (a test)", {})
