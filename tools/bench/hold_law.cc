// The cheapest law there is, as a C++ plug-in: each robot keeps its speed and heading. The
// reference the Python-law benchmark (tools/bench/python_law_bench.py) measures a Python law's
// overhead against: the same law, the same runs, only the seam differs.

#include <formation/law_api.h>

#include <vector>

namespace {

class HoldLaw : public formation::Law {
 public:
  explicit HoldLaw(const std::vector<formation::LawRobot>&) {}
  void Compute(const formation::LawInputs& in, const int* robots, int count, double*,
               const formation::LawOutputs& out) const override {
    for (int r = 0; r < count; ++r) {
      out.v_cmd[robots[r]] = in.v[robots[r]];
      out.theta_cmd[robots[r]] = in.theta[robots[r]];
    }
  }
};

}  // namespace

FORMATION_REGISTER_LAW(HoldLaw, "hold_cpp", "keeps speed and heading (a benchmark)", {})
