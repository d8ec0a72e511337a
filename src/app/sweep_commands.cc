// `formation sweep` and `formation collect`.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "app/commands.h"
#include "app/processes.h"
#include "common/error.h"
#include "common/number_format.h"
#include "common/output_file.h"
#include "run/run_directory.h"
#include "sweep/sweep_file.h"
#include "sweep/sweep_runner.h"

namespace formation {
namespace fs = std::filesystem;
namespace {

// "I/N" of --shard.
void ParseShard(const std::string& text, int* shard, int* shards) {
  // More shards than this are more than any cluster's array; each shard is a process.
  constexpr long long kMaxShards = 1000000;
  long long i = 0, n = 0;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%lld/%lld%c", &i, &n, &extra) != 2 || n < 1 || i < 1 || i > n) {
    throw InputError("--shard " + text + ": expected I/N with 1 <= I <= N, e.g. 2/8");
  }
  if (n > kMaxShards) {
    throw InputError("--shard " + text + ": N = " + std::to_string(n) + " shards; at most " +
                     std::to_string(kMaxShards) + " are supported");
  }
  *shard = static_cast<int>(i), *shards = static_cast<int>(n);
}

void PrintDryRun(const Sweep& sweep, const std::string& out_dir) {
  const std::string on = sweep.compares() ? NameList(sweep.backends, sweep.backends.size()) +
                                                ", each compared with " + sweep.backends[0]
                                          : sweep.backends[0];
  std::printf("%s: %ld cases (%ld grid points x %ld samples) on %s, into %s\n", sweep.name.c_str(),
              sweep.cases, sweep.grid_points, sweep.samples, on.c_str(), out_dir.c_str());
  const std::vector<std::string> columns = sweep.value_columns();
  const long shown = std::min(sweep.cases, 5L);
  for (long c = 0; c < shown; ++c) {
    const SweepCase resolved = ResolveCase(sweep, c);
    std::printf("  case %ld:", c);
    for (size_t v = 0; v < columns.size(); ++v) {
      std::printf(" %s=%s", columns[v].c_str(), resolved.values[v].c_str());
    }
    std::printf("\n");
    for (const SceneOverride& change : resolved.overrides) {
      std::printf("      %s = %s\n", change.key_path.c_str(), change.value.c_str());
    }
  }
  if (sweep.cases > shown) std::printf("  ... and %ld more\n", sweep.cases - shown);
}

int SubmitToSlurm(const Sweep& sweep, const SweepCommandOptions& options, const fs::path& out) {
  const fs::path dir = fs::absolute(out).lexically_normal();
  const int shards =
      static_cast<int>(std::min<long>(sweep.cases, options.shards > 0 ? options.shards : 16));
  const int cpus = options.cpus_per_task > 0 ? options.cpus_per_task
                   : options.jobs > 0        ? options.jobs
                                             : 1;
  const std::string self = FormationExecutable().string();
  // The tasks load the same plug-in laws, from wherever they run.
  std::string plugins;
  for (const std::string& plugin : options.plugins) {
    plugins += " --plugin " + ShellQuoted(fs::absolute(plugin).string());
  }
  // And the same Python laws (NAME=FILE.py:CLASS, the file made absolute).
  for (const std::string& law : options.python_laws) {
    const size_t equals = law.find('='), colon = law.rfind(':');
    const bool well_formed = equals != std::string::npos && colon != std::string::npos &&
                             colon > equals + 1;
    const std::string given =
        well_formed ? law.substr(0, equals + 1) +
                          fs::absolute(law.substr(equals + 1, colon - equals - 1)).string() +
                          law.substr(colon)
                    : law;
    plugins += " --python-law " + ShellQuoted(given);
  }
  const fs::path slurm = dir / "slurm";
  std::error_code error;
  fs::create_directories(slurm, error);
  if (error) throw InputError(slurm.string() + ": cannot create: " + error.message());
  std::string common = "#SBATCH --cpus-per-task=" + std::to_string(cpus) + "\n";
  if (!options.partition.empty()) common += "#SBATCH --partition=" + options.partition + "\n";
  if (!options.time_limit.empty()) common += "#SBATCH --time=" + options.time_limit + "\n";
  std::string array = "0-" + std::to_string(shards - 1);
  if (options.array_parallelism > 0) array += "%" + std::to_string(options.array_parallelism);
  const std::string sweep_script =
      "#!/bin/sh\n# Written by formation sweep --slurm: task i runs shard i+1 of " +
      std::to_string(shards) + " (case c belongs to shard c % " + std::to_string(shards) +
      " + 1).\n#SBATCH --job-name=" + sweep.name + "\n#SBATCH --array=" + array + "\n" + common +
      "#SBATCH --output=" + (slurm / "shard-%a.out").string() + "\n" + "exec " + ShellQuoted(self) +
      " sweep " + ShellQuoted((dir / "sweep.yaml").string()) + " --out " +
      ShellQuoted(dir.string()) + " --shard $((SLURM_ARRAY_TASK_ID + 1))/" +
      std::to_string(shards) + " --jobs ${SLURM_CPUS_PER_TASK:-1}" + plugins + "\n";
  const std::string collect_script =
      "#!/bin/sh\n# Written by formation sweep --slurm: builds the tables once every shard has "
      "ended.\n#SBATCH --job-name=" +
      sweep.name + "-collect\n#SBATCH --cpus-per-task=1\n" +
      (options.partition.empty() ? std::string()
                                 : "#SBATCH --partition=" + options.partition + "\n") +
      "#SBATCH --output=" + (slurm / "collect.out").string() + "\nexec " + ShellQuoted(self) +
      " collect " + ShellQuoted(dir.string()) + plugins + "\n";
  for (const auto& [name, text] :
       {std::pair<const char*, std::string>{"sweep.sbatch", sweep_script},
        {"collect.sbatch", collect_script}}) {
    const std::string failure = WriteFileAtomically((slurm / name).string(), text);
    if (!failure.empty()) throw InputError(failure);
  }
  std::printf("wrote %s/sweep.sbatch (%d array tasks, %d CPUs each) and collect.sbatch\n",
              slurm.c_str(), shards, cpus);
  if (options.dry_run) {
    std::printf(
        "--dry-run: not submitted; submit with\n  sbatch --parsable %s/sweep.sbatch\n"
        "  sbatch --dependency=afterany:<array job id> %s/collect.sbatch\n",
        slurm.c_str(), slurm.c_str());
    return kExitOk;
  }
  const std::string array_id =
      Capture("sbatch --parsable " + ShellQuoted((slurm / "sweep.sbatch").string()));
  const std::string collect_id =
      Capture("sbatch --parsable --dependency=afterany:" + array_id.substr(0, array_id.find(';')) +
              " " + ShellQuoted((slurm / "collect.sbatch").string()));
  std::printf(
      "submitted job array %s (%d tasks) and collect job %s (after the array)\n"
      "watch: squeue -j %s,%s; the tables appear in %s when collect ends (log: %s)\n",
      array_id.c_str(), shards, collect_id.c_str(), array_id.c_str(), collect_id.c_str(),
      dir.c_str(), (slurm / "collect.out").c_str());
  return kExitOk;
}

}  // namespace

int SweepCommand(const SweepCommandOptions& options) {
  std::vector<SceneOverride> set;
  for (const std::string& text : options.set) set.push_back(ParseSetOption(text));
  int shard = 1, shards = 1;
  if (!options.shard.empty()) ParseShard(options.shard, &shard, &shards);
  Sweep sweep = LoadSweepFile(options.sweep_path, set,
                              RequestLaws(options.plugins, options.python_law_entries));
  sweep.model_path = options.model_path;
  const std::string out =
      options.out_dir.empty() ? DefaultSweepDirectory(options.sweep_path) : options.out_dir;
  if (options.dry_run && !options.slurm) {
    PrintDryRun(sweep, out);
    return kExitOk;
  }
  // Shards of one sweep (Slurm's array tasks) write their cases side by side.
  const DirectoryLock claim =
      ClaimForNewResult(out, DirectoryKind::kSweep, Existing::kKeep, /*shared=*/shards > 1);
  PrepareSweepDirectory(sweep, out, options.force);
  if (options.slurm) {
    if (options.report) {
      std::fprintf(stderr,
                   "formation: --report: the cases run later on the cluster; `formation report "
                   "%s` writes the page once `formation collect` has the tables\n",
                   out.c_str());
    }
    return SubmitToSlurm(sweep, options, out);
  }

  SweepOptions run;
  run.out_dir = out;
  run.jobs = options.jobs;
  run.shard = shard;
  run.shards = shards;
  run.progress = !options.quiet;
  run.stop_requested = options.stop_requested;
  run.laws = options.laws;
  const auto start = std::chrono::steady_clock::now();
  const SweepOutcome outcome = RunSweep(sweep, run);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!options.quiet || outcome.interrupted) {
    std::fprintf(stderr,
                 "%s%s: ran %ld of %ld cases%s in %.1f s (%ld failed; %ld were done already)\n",
                 sweep.name.c_str(), shards > 1 ? (" shard " + options.shard).c_str() : "",
                 outcome.ran, outcome.shard_cases - outcome.already_done,
                 shards > 1 ? " of this shard" : "", wall, outcome.failed, outcome.already_done);
  }
  if (outcome.interrupted) {
    std::fprintf(stderr,
                 "formation: interrupted; every case written is whole. Run the same command "
                 "again to run the %ld missing cases\n",
                 outcome.missing);
    return kExitInterrupted;
  }
  if (!options.quiet) {
    if (outcome.tables_written) {
      std::fprintf(stderr, "wrote %s/{results.csv,points.csv,timings.csv}\n", out.c_str());
    } else {
      std::fprintf(stderr,
                   "%ld cases of other shards are still missing; `formation collect %s` builds "
                   "the tables once they are done%s\n",
                   outcome.missing, out.c_str(),
                   options.report ? ", and `formation report` the page" : "");
    }
  }
  if (options.report && outcome.tables_written) {
    return ReportAfter(out, kExitOk, "auto", options.quiet, options.model_path);
  }
  return kExitOk;
}

int CollectCommand(const std::string& sweep_dir, const std::shared_ptr<const LawCatalog>& laws) {
  const DirectoryLock claim = ClaimToAddTo(sweep_dir);
  const CollectOutcome outcome = CollectSweep(sweep_dir, laws);
  std::fprintf(stderr,
               "%s: %ld of %ld cases collected (%ld missing, %ld failed); wrote "
               "results.csv, points.csv and timings.csv\n",
               sweep_dir.c_str(), outcome.present, outcome.cases, outcome.cases - outcome.present,
               outcome.failed);
  return kExitOk;
}

}  // namespace formation
