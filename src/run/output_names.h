#pragma once
// The names the project writes into each kind of result directory. A directory holding a
// name not listed here holds someone else's file, which nothing in the project replaces.

#include <filesystem>
#include <string>

namespace formation {

/// What a directory holds, which decides the names the project writes into it.
enum class DirectoryKind {
  kRun,             ///< one backend's run: scene.yaml, summary.json, logs, figures, frames/
  kComparison,      ///< a comparison: a directory per backend, comparison.csv/json, figures
  kSweep,           ///< a sweep: sweep.yaml, cases/, the tables, slurm/, its figures
  kFrames,          ///< frame_NNNNN.png and the sequence's timing.json
  kIdentification,  ///< `formation identify`: identify.json, identify.csv, its figure, the block
};

/// The lock file that marks a directory as the project's (run_directory.h says how).
inline constexpr char kLockName[] = ".formation";
/// What a run or comparison holds while it is being written.
inline constexpr char kUnfinishedName[] = "unfinished.json";

/// What a writer leaves for a moment: NAME.tmp.PID.N, NAME.tmp.png, report.html.tmp, the
/// frames directory's write probe.
bool IsTemporaryName(const std::string& name);

/// A directory, not a symbolic link to one (removing a link never touches what it points to).
bool IsDirectoryEntry(const std::filesystem::directory_entry& entry);

/// The first entry anywhere under `dir`, a directory of `kind`, that the project does not write
/// there, or "".
std::string FirstForeignEntry(const std::string& dir, DirectoryKind kind);

/// Whether `dir` holds any entry (`besides_lock`: other than the lock file).
bool HoldsAnything(const std::string& dir, bool besides_lock);

/// Some entry of `dir` other than the lock file, or `dir` itself when it holds none.
std::string AnyEntry(const std::string& dir);

}  // namespace formation
