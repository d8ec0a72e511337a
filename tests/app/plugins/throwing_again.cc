// A second plug-in that registers the law name "throwing", as throwing_law.cc does: loading
// both must be refused, naming both libraries (tests/app/plugin_test.cc).

#include <formation/law_api.h>

#include <vector>

namespace {

class Again : public formation::Controller {
 public:
  explicit Again(const std::vector<formation::LawRobot>&) {}
  void Compute(const formation::LawInputs& in, const int* robots, int count, double*,
               const formation::LawOutputs& out) const override {
    for (int r = 0; r < count; ++r) {
      out.v_cmd[robots[r]] = in.v[robots[r]];
      out.theta_cmd[robots[r]] = in.theta[robots[r]];
    }
  }
};

}  // namespace

FORMATION_REGISTER_LAW(Again, "throwing", "holds each robot's command (a test)", {})
