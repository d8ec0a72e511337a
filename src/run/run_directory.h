#pragma once
// Directories the project writes results into (a run, a comparison, a sweep, a sequence of
// frames) belong to one writer at a time, say when they are unfinished, and never lose a file
// the project did not write.
//
// - Every writer holds the lock of directory_lock.h on DIR/.formation for its whole life.
// - DIR/.formation also marks the directory as the project's: a directory that holds anything
//   without it holds someone else's files, and nothing in it is replaced, with or without
//   --force. In one that has it, every entry must be a name the project writes there
//   (output_names.h).
// - A run or comparison holds unfinished.json (pid, host, start time, command) from before its
//   first byte until its summary is written; one left without a live holder is a run whose
//   process is gone, refused without --force and named so by report, plot and render.
// - Replacing (--force) removes exactly the names the project writes (recursively for frames/,
//   the backends' directories, cases/), after checking that the whole tree holds nothing else.

#include <string>

#include "run/directory_lock.h"
#include "run/output_names.h"

namespace formation {

/// What a claim does with the results a directory already holds.
enum class Existing {
  kRefuse,   ///< refused (InputError) when it holds a result or an unfinished run
  kReplace,  ///< removed, every name the project wrote (--force)
  kKeep,     ///< kept (a sweep resumes its cases)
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

}  // namespace formation
