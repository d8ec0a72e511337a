#include "run/directory_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <vector>

#include "common/error.h"
#include "run/output_names.h"

namespace formation {
namespace fs = std::filesystem;
namespace {

// ---- Who holds a lock ------------------------------------------------------------------

// The processes that hold a flock on the file open as `descriptor`, from /proc/locks.
std::vector<long> LockHolders(int descriptor) {
  struct stat status {};
  std::vector<long> holders;
  if (::fstat(descriptor, &status) != 0) return holders;
  std::ifstream locks("/proc/locks");
  std::string line;
  while (std::getline(locks, line)) {
    // "1: FLOCK  ADVISORY  WRITE 1234 08:01:5678 0 EOF"; waiting lines have "->".
    std::istringstream fields(line);
    std::string number, type, advisory, mode, pid, file;
    if (!(fields >> number >> type) || type == "->") continue;
    if (!(fields >> advisory >> mode >> pid >> file) || type != "FLOCK") continue;
    unsigned major = 0, minor = 0;
    unsigned long inode = 0;
    if (std::sscanf(file.c_str(), "%x:%x:%lu", &major, &minor, &inode) != 3) continue;
    if (inode == status.st_ino && major == ::major(status.st_dev) &&
        minor == ::minor(status.st_dev)) {
      holders.push_back(std::atol(pid.c_str()));
    }
  }
  return holders;
}

std::string HolderDescription(int descriptor) {
  const std::vector<long> holders = LockHolders(descriptor);
  if (holders.empty()) return "another process";
  std::string text = "process " + std::to_string(holders.front());
  const std::string command = CommandOf(holders.front());
  if (!command.empty()) text += " (" + command + ")";
  if (holders.size() > 1) text += " and " + std::to_string(holders.size() - 1) + " more";
  return text;
}

// ---- Locks held by this process ------------------------------------------------------------

struct HeldLock {
  int descriptor = -1;
  int holders = 0;
  bool made = false;  // the directory was made by the lock: removed again if left empty
};

std::mutex& HeldMutex() {
  static std::mutex mutex;
  return mutex;
}
std::map<std::string, HeldLock>& Held() {
  static std::map<std::string, HeldLock> held;
  return held;
}

// Opens (creating it) and locks DIR/.formation without waiting. Returns the descriptor, or -1
// with `*holder` saying who has it. Throws InputError when the file cannot be made.
int OpenAndLock(const fs::path& dir, bool shared, std::string* holder) {
  const fs::path path = dir / kLockName;
  const int descriptor = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (descriptor < 0) {
    throw OutputError(dir.string() + ": cannot write into the directory: " + std::strerror(errno));
  }
  if (::flock(descriptor, (shared ? LOCK_SH : LOCK_EX) | LOCK_NB) != 0) {
    const int error = errno;
    if (error == EWOULDBLOCK) {
      *holder = HolderDescription(descriptor);
      ::close(descriptor);
      return -1;
    }
    // A file system without locks (rare; NFS maps flock to its own locks): nothing to hold.
  }
  return descriptor;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace

// The command line of process `pid`, arguments joined by spaces; "" when it cannot be read.
std::string CommandOf(long pid) {
  std::string text = ReadFile("/proc/" + std::to_string(pid) + "/cmdline");
  while (!text.empty() && text.back() == '\0') text.pop_back();
  for (char& c : text) {
    if (c == '\0') c = ' ';
    if (static_cast<unsigned char>(c) < 0x20) c = '?';
  }
  constexpr size_t kLongest = 200;
  if (text.size() > kLongest) text = text.substr(0, kLongest) + "...";
  return text;
}

std::string DirectoryKey(const std::string& dir) {
  std::error_code error;
  fs::path path = fs::weakly_canonical(fs::absolute(dir), error).lexically_normal();
  if (!path.has_filename()) path = path.parent_path();
  return path.string();
}

bool HeldHere(const std::string& dir) {
  const std::lock_guard<std::mutex> guard(HeldMutex());
  return Held().count(DirectoryKey(dir)) > 0;
}

void KeepWhenReleased(const std::string& dir) {
  const std::lock_guard<std::mutex> guard(HeldMutex());
  auto held = Held().find(DirectoryKey(dir));
  if (held != Held().end()) held->second.made = false;
}

DirectoryLock::~DirectoryLock() {
  if (key_.empty()) return;
  const std::lock_guard<std::mutex> guard(HeldMutex());
  auto held = Held().find(key_);
  if (held != Held().end() && --held->second.holders == 0) {
    // A directory made for a run that never began (bad input found after the claim) goes
    // again, so a refused run leaves nothing behind.
    if (held->second.made && !HoldsAnything(key_, true)) {
      std::error_code ignored;
      fs::remove(fs::path(key_) / kLockName, ignored);
      fs::remove(key_, ignored);
    }
    if (held->second.descriptor >= 0) ::close(held->second.descriptor);
    Held().erase(held);
  }
}

DirectoryLock::DirectoryLock(DirectoryLock&& other) noexcept : key_(std::move(other.key_)) {
  other.key_.clear();
}

DirectoryLock& DirectoryLock::operator=(DirectoryLock&& other) noexcept {
  if (this != &other) {
    DirectoryLock released(std::move(*this));
    key_ = std::move(other.key_);
    other.key_.clear();
  }
  return *this;
}

// Locks `dir` (made if missing). Unless `adopt`, a directory that holds anything but no lock
// file is someone else's: refused, and no lock file is put into it.
DirectoryLock LockForWriting(const std::string& dir, bool shared, bool adopt) {
  const std::string key = DirectoryKey(dir);
  DirectoryLock lock;
  {
    const std::lock_guard<std::mutex> guard(HeldMutex());
    auto held = Held().find(key);
    if (held != Held().end()) {
      ++held->second.holders;
      lock.key_ = key;
      return lock;
    }
  }
  std::error_code error;
  const bool existed = fs::exists(dir, error);
  if (existed && !fs::is_directory(dir, error)) {
    throw InputError(dir + ": exists and is not a directory; choose another --out");
  }
  if (!existed && fs::is_symlink(fs::symlink_status(dir, error))) {
    throw InputError(dir + ": a symbolic link to " + fs::read_symlink(dir, error).string() +
                     ", which does not exist; remove the link or choose another --out");
  }
  fs::create_directories(dir, error);
  // Not bad input but an output that cannot be written: BeginResult says so.
  if (error) return lock;
  // Entries first, the lock file after: another writer that makes the directory at the same
  // moment puts its lock file in before anything else, so this order never mistakes it for a
  // folder of the user's.
  if (!adopt && HoldsAnything(dir, true) && !fs::exists(fs::path(dir) / kLockName)) {
    throw InputError(AnyEntry(dir) +
                     ": not written by formation (the directory has no .formation file), and "
                     "formation never overwrites or deletes files it did not write, with or "
                     "without --force; choose another --out");
  }
  std::string holder;
  const int descriptor = OpenAndLock(dir, shared, &holder);
  if (descriptor < 0) {
    throw InputError(dir + ": in use by " + holder +
                     "; a directory takes one writer at a time: wait for it to finish or "
                     "choose another --out");
  }
  const std::lock_guard<std::mutex> guard(HeldMutex());
  HeldLock& held = Held()[key];
  held.descriptor = descriptor;
  held.holders = 1;
  held.made = !existed;
  lock.key_ = key;
  return lock;
}

DirectoryLock LockCaseDirectory(const std::string& case_dir) {
  return LockForWriting(case_dir, false, true);
}

std::string MoveLockedDirectory(DirectoryLock* lock, const std::string& to) {
  if (!lock->held()) return to + ": the directory to move was not locked";
  const std::lock_guard<std::mutex> guard(HeldMutex());
  const auto held = Held().find(lock->key_);
  if (held == Held().end()) return to + ": the directory to move was not locked";
  std::error_code error;
  fs::rename(lock->key_, to, error);
  if (error) return to + ": cannot rename " + lock->key_ + " to it: " + error.message();
  const std::string key = DirectoryKey(to);
  const HeldLock moved = held->second;
  Held().erase(held);
  Held()[key] = moved;
  lock->key_ = key;
  return "";
}

}  // namespace formation
