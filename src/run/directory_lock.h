#pragma once
// The advisory lock (flock) on DIR/.formation that a directory's one writer holds for its
// whole life. The kernel drops it when the process dies, so a SIGKILL never leaves a stale
// lock; a second writer is refused at once, naming the process that holds it. Within a
// process locks are counted, so a command that holds a directory can hand it to another
// (`run --report`).

#include <string>

namespace formation {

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

/// Locks `dir`, made if missing (`shared`: beside other shards of the same sweep); a lock this
/// process holds is just held again. Unless `adopt`, a directory that holds anything but no
/// lock file is someone else's: refused (InputError), and no lock file is put into it. A
/// directory it made is removed again when released with nothing written into it.
DirectoryLock LockForWriting(const std::string& dir, bool shared, bool adopt);

/// Locks `case_dir`, a sweep case's temporary directory, so that RemoveAbandonedCases keeps
/// it while the case runs.
DirectoryLock LockCaseDirectory(const std::string& case_dir);

/// Renames the directory *lock holds to `to`; the lock (a file inside) moves with it, and this
/// process then holds `to` as it held the old name. Returns "" or what went wrong.
std::string MoveLockedDirectory(DirectoryLock* lock, const std::string& to);

/// Whether this process holds a lock on `dir`.
bool HeldHere(const std::string& dir);

/// Keeps `dir` when its lock is released, even if it was made by the lock: a result has begun.
void KeepWhenReleased(const std::string& dir);

/// `dir` as the locks know it: absolute and normal, without a trailing separator.
std::string DirectoryKey(const std::string& dir);

/// The command line of process `pid`, arguments joined by spaces; "" when it cannot be read.
std::string CommandOf(long pid);

}  // namespace formation
