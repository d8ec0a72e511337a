#pragma once
// Directories the project writes results into (a run, a comparison, a sweep, a sequence of
// frames) belong to one writer at a time, say when they are unfinished, and never lose a file
// the project did not write.
//
// - Every writer holds an advisory lock (flock) on DIR/.formation for its whole life. The
//   kernel drops it when the process dies, so a SIGKILL never leaves a stale lock; a second
//   writer is refused at once, naming the process that holds it. Locks are re-entrant within
//   a process (`run --report` holds its directory while the report adds to it).
// - DIR/.formation also marks the directory as the project's: a directory that holds anything
//   without it holds someone else's files, and nothing in it is replaced, with or without
//   --force. In one that has it, every entry must be a name the project writes there.
// - A run or comparison holds unfinished.json (pid, host, start time, command) from before its
//   first byte until its summary is written; one left without a live holder is a run whose
//   process is gone, refused without --force and named so by report, plot and render.
// - Replacing (--force) removes exactly the names the project writes (recursively for frames/,
//   the backends' directories, cases/), after checking that the whole tree holds nothing else.

#include <string>

namespace formation {

/// What a directory holds, which decides the names the project writes into it.
enum class DirectoryKind {
  kRun,         ///< one backend's run: scene.yaml, summary.json, logs, figures, frames/
  kComparison,  ///< a comparison: a directory per backend, comparison.csv/json, figures
  kSweep,       ///< a sweep: sweep.yaml, cases/, the tables, slurm/, its figures
  kFrames,      ///< frame_NNNNN.png and the sequence's timing.json
  kIdentification,  ///< `formation identify`: identify.json, identify.csv, its figure, the block
};

/// What a claim does with the results a directory already holds.
enum class Existing {
  kRefuse,   ///< refused (InputError) when it holds a result or an unfinished run
  kReplace,  ///< removed, every name the project wrote (--force)
  kKeep,     ///< kept (a sweep resumes its cases)
};

/// A held lock on a directory; released when the last holder in this process goes.
class DirectoryLock {
 public:
  DirectoryLock() = default;
  ~DirectoryLock();
  DirectoryLock(DirectoryLock&& other) noexcept;
  DirectoryLock& operator=(DirectoryLock&& other) noexcept;
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

  bool held() const { return !key_.empty(); }

 private:
  friend DirectoryLock LockForWriting(const std::string& dir, bool shared, bool adopt);
  friend std::string MoveLockedDirectory(DirectoryLock* lock, const std::string& to);
  std::string key_;  // the directory's absolute, normal path
};

/// Claims `dir` for a new result of `kind`, writing nothing but the lock: makes it if missing
/// and locks it (`shared`: beside other shards of the same sweep), refuses (InputError, naming
/// the file) a directory with files the project did not write and, under kRefuse, one that
/// holds a result or an unfinished run. Already held by this process: just held again. A
/// directory it made is removed again if released before anything was written into it.
DirectoryLock ClaimForNewResult(const std::string& dir, DirectoryKind kind, Existing existing,
                                bool shared = false);

/// Once every check has passed, as the result's first write into its claimed directory:
/// removes the earlier result under kReplace (not what this process holds) and, for a run or
/// comparison, writes unfinished.json. Returns "" or why it could not.
std::string BeginResult(const std::string& dir, DirectoryKind kind, Existing existing);

/// Marks a claimed run or comparison finished (removes unfinished.json): "" or the error.
std::string MarkFinished(const std::string& dir);

/// Locks an existing run, comparison or sweep directory to add figures, frames or a page to
/// it. Throws InputError when another process holds it or it holds an unfinished run.
DirectoryLock ClaimToAddTo(const std::string& dir);

/// "" unless `dir` holds an unfinished run whose writer is gone; then what to say about it
/// ("runs/x: an unfinished run: the process that wrote it (pid 12, started ...) is gone ...").
std::string UnfinishedRun(const std::string& dir);

/// Removes the temporary case directories under `cases_dir` whose writer is gone (killed
/// shards leave them); a live writer's are kept. Returns how many were removed.
int RemoveAbandonedCases(const std::string& cases_dir);

/// Locks `case_dir`, a sweep case's temporary directory, so that RemoveAbandonedCases keeps
/// it while the case runs.
DirectoryLock LockCaseDirectory(const std::string& case_dir);

/// Renames the directory *lock holds to `to`; the lock (a file inside) moves with it, and this
/// process then holds `to` as it held the old name. Returns "" or what went wrong.
std::string MoveLockedDirectory(DirectoryLock* lock, const std::string& to);

}  // namespace formation
