// `formation plot`: the figures of a run, comparison or sweep directory.
#include "app/commands.h"

#include <filesystem>
#include <string>

#include "app/processes.h"
#include "common/error.h"
#include "formation_version.h"
#include "run/run_directory.h"

namespace formation {
namespace fs = std::filesystem;

int PlotCommand(const std::string& run_dir, bool quiet) {
  const DirectoryLock claim = ClaimToAddTo(run_dir);
  const bool is_sweep = fs::exists(fs::path(run_dir) / "sweep.yaml");
  // A comparison of any backends: comparison.json names them.
  const bool is_comparison = !ComparisonBackends(run_dir).empty();
  if (!is_sweep && !is_comparison && !fs::exists(fs::path(run_dir) / "trajectory.csv")) {
    throw InputError(run_dir +
                     ": not a run, comparison or sweep directory (no trajectory.csv or "
                     "sweep.yaml); make one with `formation run SCENE --out " +
                     run_dir + "`");
  }
  const int status =
      is_sweep ? RunPythonScript("plot_sweep.py", kFormationSweepPlotScript, {run_dir}, quiet)
               : RunPythonScript("plot_run.py", kFormationPlotScript, {run_dir}, quiet);
  return status == 0 ? kExitOk : kExitBadInput;
}

}  // namespace formation
