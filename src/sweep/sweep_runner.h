#pragma once
// Running a sweep's cases into a directory, and collecting them into tables:
//
//   DIR/sweep.yaml                       the resolved sweep (a changed one is refused)
//   DIR/cases/<case>/<backend>/          summary.json, scene.yaml (+ CSVs with outputs: logs)
//   DIR/cases/<case>/comparison.json     when the sweep lists two or more backends
//   DIR/cases/<case>/row.csv             the case's rows of results.csv
//   DIR/cases/<case>/timing.csv          its wall times (kept out of the tables)
//   DIR/results.csv, DIR/points.csv      when every case is done (collect)
//   DIR/timings.csv                      every case's wall time per backend
//
// A case is written under a temporary name and renamed when whole, so a sweep stopped at any
// moment (Ctrl-C, a scheduler's SIGTERM, a node lost) holds only whole cases, and running it
// again runs only the missing ones. The tables are built from the case directories alone, in
// case order, so they are the same bytes whatever the jobs, shards or machines that ran them.

#include <atomic>
#include <map>
#include <string>
#include <vector>

#include "formation/laws.h"
#include "sweep/sweep_file.h"

namespace formation {

struct SweepOptions {
  std::string out_dir;  ///< "" = runs/<sweep file stem>
  int jobs = 0;         ///< cases run at once; 0 = one per core
  int shard = 1;        ///< this process runs the cases c with c % shards == shard − 1
  int shards = 1;
  bool force = false;    ///< replace a different sweep already in out_dir
  bool progress = true;  ///< a progress line on stderr
  const std::atomic<bool>* stop_requested = nullptr;
  /// Laws given with every case's runs (Python laws), as RunRequest::laws.
  std::map<std::string, LawFactory> laws;
};

struct SweepOutcome {
  std::string out_dir;
  long shard_cases = 0;   ///< cases of this shard
  long already_done = 0;  ///< of them, whole before this run
  long ran = 0;           ///< run now and written whole
  long failed = 0;        ///< of those, with a row whose status is not ok
  bool interrupted = false;
  long missing = 0;  ///< cases of the whole sweep not yet done
  bool tables_written = false;
};

/// How one case went (RunSweepCase).
struct CaseOutcome {
  bool failed = false;       ///< a row's status is not ok
  bool interrupted = false;  ///< stopped by stop_requested; nothing was kept
  std::string error;         ///< the case could not be written (nothing was kept)
};

/// Runs case `index` of `sweep` into CASES_DIR/<case>: written under a temporary name (of
/// this process and `worker`) and renamed when whole. The unit of work of RunSweep.
CaseOutcome RunSweepCase(const Sweep& sweep, long index, const std::string& cases_dir, int worker,
                         const std::atomic<bool>* stop_requested,
                         const std::map<std::string, LawFactory>& laws = {});

/// Default directory of a sweep file: runs/<file stem>.
std::string DefaultSweepDirectory(const std::string& sweep_path);

/// Makes out_dir for `sweep` and writes sweep.yaml; refuses (InputError) a directory that
/// holds a different sweep unless `force`, which then removes its cases and tables.
void PrepareSweepDirectory(const Sweep& sweep, const std::string& out_dir, bool force);

/// Runs this shard's missing cases on options.jobs threads, then, when no case of the sweep
/// is missing, writes the tables. out_dir must have been prepared.
SweepOutcome RunSweep(const Sweep& sweep, const SweepOptions& options);

struct CollectOutcome {
  long cases = 0;
  long present = 0;
  long failed = 0;  ///< cases with a row whose status is not ok
};

/// Writes results.csv, points.csv and timings.csv of the sweep in `dir` from the cases there
/// (those missing are left out and counted), its scene read with `laws` (the sweep's plug-ins).
/// Throws InputError when dir holds no sweep.
CollectOutcome CollectSweep(const std::string& dir,
                            const std::shared_ptr<const LawCatalog>& laws = BuiltInLaws());

/// The case's directory name under DIR/cases (zero-padded, so that names sort by number).
std::string CaseDirectoryName(const Sweep& sweep, long index);

/// The header of results.csv.
std::string ResultsHeader(const Sweep& sweep);

}  // namespace formation
