#include "run/run_directory.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include "common/error.h"
#include "common/number_format.h"
#include "common/output_file.h"
#include "common/test_hold.h"
#include "run/backends.h"

namespace formation {
namespace fs = std::filesystem;
namespace {

constexpr char kLockName[] = ".formation";
constexpr char kUnfinishedName[] = "unfinished.json";
// A temporary case directory without a lock file yet is this young at most, unless its
// writer died between making it and locking it.
constexpr double kUnlockedCaseGrace = 60.0;  // [s]

// ---- The names the project writes ---------------------------------------------------------

enum class EntryKind {
  kFile, kRun, kComparison, kCase, kSweep, kFrames, kCases, kSlurm, kIdentification
};

bool StartsWith(const std::string& text, const char* prefix) { return text.rfind(prefix, 0) == 0; }
bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// What a writer leaves for a moment: NAME.tmp.PID.N, a figure's NAME.tmp.png, report.html.tmp,
// the frames directory's write probe.
bool IsTemporary(const std::string& name) {
  return name.find(".tmp.") != std::string::npos || EndsWith(name, ".tmp") || name == ".write_test";
}

bool IsFrameName(const std::string& name) {
  if (!StartsWith(name, "frame_") || !EndsWith(name, ".png")) return false;
  const std::string digits = name.substr(6, name.size() - 10);
  return !digits.empty() && digits.find_first_not_of("0123456789") == std::string::npos;
}

bool IsBackendName(const std::string& name) {
  for (const Backend& backend : Backends()) {
    if (backend.name == name) return true;
  }
  return false;
}

// The figures of plot_run.py: a run's six and a comparison's deviation.
bool IsRunFigure(const std::string& name) {
  static const std::set<std::string> figures = {"trajectories.png",     "formation_distances.png",
                                                "formation_angles.png", "speed_commands.png",
                                                "heading_commands.png", "tracking_errors.png",
                                                "deviation.png"};
  return figures.count(name) > 0;
}

bool IsRunFile(const std::string& name) {
  static const std::set<std::string> files = {"scene.yaml", "summary.json", "timing.json",
                                              "trajectory.csv", "perceived.csv"};
  if (files.count(name) || IsRunFigure(name) || EndsWith(name, ".mp4")) return true;
  for (const Backend& backend : Backends()) {
    for (const std::string& log : backend.log_files) {
      if (log == name) return true;
    }
  }
  return false;
}

// What `name` is inside a directory of `kind`, or nothing when the project never writes it.
std::optional<EntryKind> KnownEntry(EntryKind kind, const std::string& name, bool directory) {
  if (name == kLockName || name == kUnfinishedName || IsTemporary(name)) {
    // A temporary directory is a case or a backend's run being written: checked as a case.
    return directory ? EntryKind::kCase : EntryKind::kFile;
  }
  const auto file = [&](bool known) -> std::optional<EntryKind> {
    return known && !directory ? std::optional<EntryKind>(EntryKind::kFile) : std::nullopt;
  };
  const auto subdirectory = [&](bool known, EntryKind as) -> std::optional<EntryKind> {
    return known && directory ? std::optional<EntryKind>(as) : std::nullopt;
  };
  switch (kind) {
    case EntryKind::kRun:
      if (name == "report.html" || IsRunFile(name)) return file(true);
      return subdirectory(name == "frames", EntryKind::kFrames);
    case EntryKind::kComparison:
    case EntryKind::kCase:
      if (name == "report.html" || name == "comparison.csv" || name == "comparison.json" ||
          name == "engines.json" || IsRunFigure(name) || EndsWith(name, ".mp4")) {
        return file(true);
      }
      // comparison_<backend>.{csv,json}: a third backend's and beyond.
      for (const char* extension : {".csv", ".json"}) {
        const std::string ext = extension;
        if (StartsWith(name, "comparison_") && EndsWith(name, ext) &&
            IsBackendName(name.substr(11, name.size() - 11 - ext.size()))) {
          return file(true);
        }
      }
      if (kind == EntryKind::kCase && (name == "row.csv" || name == "timing.csv")) {
        return file(true);
      }
      if (name == "frames") return subdirectory(true, EntryKind::kFrames);
      return subdirectory(IsBackendName(name), EntryKind::kRun);
    case EntryKind::kSweep:
      if (name == "sweep.yaml" || name == "results.csv" || name == "points.csv" ||
          name == "timings.csv" || name == "report.html" ||
          (StartsWith(name, "sweep_") && EndsWith(name, ".png"))) {
        return file(true);
      }
      if (name == "cases") return subdirectory(true, EntryKind::kCases);
      return subdirectory(name == "slurm", EntryKind::kSlurm);
    case EntryKind::kCases:
      return subdirectory(name.find_first_not_of("0123456789") == std::string::npos,
                          EntryKind::kCase);
    case EntryKind::kSlurm:
      return file(EndsWith(name, ".sbatch") || EndsWith(name, ".out"));
    case EntryKind::kFrames:
      return file(IsFrameName(name) || name == "timing.json" || EndsWith(name, ".mp4"));
    case EntryKind::kIdentification:
      return file(name == "identify.json" || name == "identify.csv" || name == "identify.png" ||
                  name == "identified.yaml");
    case EntryKind::kFile:
      break;
  }
  return std::nullopt;
}

EntryKind EntryKindOf(DirectoryKind kind) {
  switch (kind) {
    case DirectoryKind::kRun:
      return EntryKind::kRun;
    case DirectoryKind::kComparison:
      return EntryKind::kComparison;
    case DirectoryKind::kSweep:
      return EntryKind::kSweep;
    case DirectoryKind::kFrames:
      return EntryKind::kFrames;
    case DirectoryKind::kIdentification:
      return EntryKind::kIdentification;
  }
  return EntryKind::kRun;
}

bool IsDirectoryEntry(const fs::directory_entry& entry) {
  std::error_code error;
  // A symbolic link is an entry of its own: removing it never touches what it points to.
  return entry.symlink_status(error).type() == fs::file_type::directory;
}

// The first entry under `dir` (a directory of `kind`) that the project does not write there,
// or "".
std::string FirstForeignEntry(const fs::path& dir, EntryKind kind) {
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    const bool directory = IsDirectoryEntry(entry);
    const std::optional<EntryKind> known = KnownEntry(kind, name, directory);
    if (!known) return entry.path().string();
    if (directory) {
      const std::string inside = FirstForeignEntry(entry.path(), *known);
      if (!inside.empty()) return inside;
    }
  }
  if (error) return dir.string() + " (cannot be listed: " + error.message() + ")";
  return "";
}

bool HoldsAnything(const fs::path& dir, bool besides_lock) {
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    if (besides_lock && entry.path().filename() == kLockName) continue;
    return true;
  }
  return false;
}

std::string AnyEntry(const fs::path& dir) {
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    if (entry.path().filename() != kLockName) return entry.path().string();
  }
  return dir.string();
}

// ---- Who holds a lock ------------------------------------------------------------------

std::string ReadFile(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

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

std::string KeyOf(const std::string& dir) {
  std::error_code error;
  fs::path path = fs::weakly_canonical(fs::absolute(dir), error).lexically_normal();
  if (!path.has_filename()) path = path.parent_path();
  return path.string();
}

bool HeldHere(const std::string& key) {
  const std::lock_guard<std::mutex> guard(HeldMutex());
  return Held().count(key) > 0;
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

std::string NowText() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

std::string HostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof(name) - 1) != 0) return "";
  return name;
}

// The value of "key" in the one-line JSON object unfinished.json holds; "" when missing.
std::string JsonField(const std::string& json, const std::string& key) {
  const std::string quoted = "\"" + key + "\": ";
  const size_t start = json.find(quoted);
  if (start == std::string::npos) return "";
  size_t at = start + quoted.size();
  if (at < json.size() && json[at] == '"') {
    std::string value;
    for (++at; at < json.size() && json[at] != '"'; ++at) {
      if (json[at] == '\\' && at + 1 < json.size()) ++at;
      value += json[at];
    }
    return value;
  }
  const size_t end = json.find_first_of(",}", at);
  return json.substr(at, end == std::string::npos ? std::string::npos : end - at);
}

void RemoveKnownEntries(const fs::path& dir) {
  std::error_code error;
  std::vector<fs::path> entries;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    if (entry.path().filename() != kLockName) entries.push_back(entry.path());
  }
  for (const fs::path& entry : entries) {
    // What this process holds (a run's frames/, claimed first) is being written, not old.
    if (HeldHere(KeyOf(entry.string()))) continue;
    fs::remove_all(entry, error);
    if (error) {
      throw InputError(entry.string() +
                       ": cannot remove it to replace the run: " + error.message());
    }
  }
}

std::string KindWord(DirectoryKind kind) {
  switch (kind) {
    case DirectoryKind::kRun:
      return "a run";
    case DirectoryKind::kComparison:
      return "a comparison";
    case DirectoryKind::kSweep:
      return "a sweep";
    case DirectoryKind::kFrames:
      return "frames";
    case DirectoryKind::kIdentification:
      return "an identification";
  }
  return "a run";
}

}  // namespace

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
  const std::string key = KeyOf(dir);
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

DirectoryLock ClaimForNewResult(const std::string& dir, DirectoryKind kind, Existing existing,
                                bool shared) {
  if (HeldHere(KeyOf(dir))) return LockForWriting(dir, shared, false);
  // Frames inside a directory this process claimed (a run's frames/) were checked with it.
  const bool adopt = kind == DirectoryKind::kFrames &&
                     HeldHere(KeyOf(fs::path(KeyOf(dir)).parent_path().string()));
  DirectoryLock lock = LockForWriting(dir, shared, adopt);
  if (!lock.held()) return lock;
  const std::string foreign = FirstForeignEntry(dir, EntryKindOf(kind));
  if (!foreign.empty()) {
    throw InputError(foreign +
                     ": not a file formation writes here, and formation never overwrites or "
                     "deletes files it did not write, with or without --force; move it away "
                     "or choose another --out");
  }
  if (existing == Existing::kRefuse) {
    const std::string unfinished = UnfinishedRun(dir);
    if (!unfinished.empty()) {
      throw InputError(unfinished +
                       "; pass --force to replace it or --out to choose another "
                       "directory");
    }
    if (HoldsAnything(dir, true)) {
      const char* marker = kind == DirectoryKind::kComparison        ? "comparison.json"
                           : kind == DirectoryKind::kIdentification ? "identify.json"
                                                                    : "summary.json";
      const fs::path named =
          fs::exists(fs::path(dir) / marker) ? fs::path(dir) / marker : fs::path(AnyEntry(dir));
      throw InputError(dir + ": already holds " + KindWord(kind) + " (" +
                       named.filename().string() +
                       "); pass --force to replace it or --out to choose another directory");
    }
  }
  HoldForTest("claimed");
  return lock;
}

std::string BeginResult(const std::string& dir, DirectoryKind kind, Existing existing) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) return dir + ": cannot create the directory: " + error.message();
  {
    const std::lock_guard<std::mutex> guard(HeldMutex());
    auto held = Held().find(KeyOf(dir));
    if (held != Held().end()) held->second.made = false;  // begun: kept from now on
  }
  try {
    if (existing == Existing::kReplace) RemoveKnownEntries(dir);
  } catch (const InputError& failure) {
    return failure.what();
  }
  if (kind != DirectoryKind::kRun && kind != DirectoryKind::kComparison &&
      kind != DirectoryKind::kIdentification) {
    return "";
  }
  const std::string marker = "{\"pid\": " + std::to_string(::getpid()) +
                             ", \"host\": " + JsonString(HostName()) + ", \"started\": \"" +
                             NowText() + "\", \"command\": " + JsonString(CommandOf(::getpid())) +
                             "}\n";
  return WriteFileAtomically((fs::path(dir) / kUnfinishedName).string(), marker);
}

std::string MarkFinished(const std::string& dir) {
  std::error_code error;
  fs::remove(fs::path(dir) / kUnfinishedName, error);
  return error
             ? (fs::path(dir) / kUnfinishedName).string() + ": cannot remove it: " + error.message()
             : "";
}

DirectoryLock ClaimToAddTo(const std::string& dir) {
  std::error_code error;
  if (!fs::is_directory(dir, error)) throw InputError(dir + ": no such directory");
  // A folder without the lock file is not the project's: putting one in would make its files
  // replaceable by a later `run --force`, so a command that adds to results refuses it whole.
  if (!HeldHere(KeyOf(dir)) && !fs::exists(fs::path(dir) / kLockName, error)) {
    throw InputError(dir +
                     ": not a run, comparison or sweep directory formation wrote (it has no "
                     ".formation file); plot, render and report add only to those, and put "
                     "nothing into other folders");
  }
  DirectoryLock lock = LockForWriting(dir, false, true);
  const std::string unfinished = UnfinishedRun(dir);
  if (!unfinished.empty()) {
    throw InputError(unfinished + "; its files end where it stopped. Run it again with --force");
  }
  return lock;
}

std::string UnfinishedRun(const std::string& dir) {
  const fs::path marker = fs::path(dir) / kUnfinishedName;
  std::error_code error;
  if (!fs::exists(marker, error)) return "";
  const std::string json = ReadFile(marker);
  const std::string pid = JsonField(json, "pid");
  const std::string started = JsonField(json, "started");
  std::string who = "the process that wrote it";
  if (!pid.empty()) {
    who += " (pid " + pid;
    const std::string host = JsonField(json, "host");
    if (!host.empty() && host != HostName()) who += " on " + host;
    if (!started.empty()) who += ", started " + started;
    who += ")";
  }
  return dir + ": an unfinished run: " + who +
         " ended before writing its summary (killed, or its machine stopped)";
}

int RemoveAbandonedCases(const std::string& cases_dir) {
  std::error_code error;
  std::vector<fs::path> abandoned;
  for (const fs::directory_entry& entry : fs::directory_iterator(cases_dir, error)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name[0] != '.' || !IsTemporary(name) || !IsDirectoryEntry(entry)) {
      continue;
    }
    // Its own descriptor, not this process's table of held locks: a live writer's lock (this
    // process's too) conflicts with it.
    const fs::path lock_path = entry.path() / kLockName;
    const int descriptor = ::open(lock_path.c_str(), O_RDWR | O_CLOEXEC);
    if (descriptor >= 0) {
      if (::flock(descriptor, LOCK_EX | LOCK_NB) == 0) abandoned.push_back(entry.path());
      ::close(descriptor);
      continue;
    }
    // Made and not locked yet, or its writer died in between: judged by its age.
    std::error_code age_error;
    const auto age = fs::file_time_type::clock::now() - fs::last_write_time(entry, age_error);
    if (!age_error && std::chrono::duration<double>(age).count() > kUnlockedCaseGrace) {
      abandoned.push_back(entry.path());
    }
  }
  int removed = 0;
  for (const fs::path& path : abandoned) {
    std::error_code ignored;
    if (fs::remove_all(path, ignored) > 0 && !ignored) ++removed;
  }
  return removed;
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
  const std::string key = KeyOf(to);
  const HeldLock moved = held->second;
  Held().erase(held);
  Held()[key] = moved;
  lock->key_ = key;
  return "";
}

}  // namespace formation
