#include "run/run_directory.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "common/error.h"
#include "common/number_format.h"
#include "common/output_file.h"
#include "common/test_hold.h"

namespace formation {
namespace fs = std::filesystem;
namespace {

// A temporary case directory without a lock file yet is this young at most, unless its
// writer died between making it and locking it.
constexpr double kUnlockedCaseGrace = 60.0;  // [s]

std::string ReadFile(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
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
    if (HeldHere(entry.string())) continue;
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

DirectoryLock ClaimForNewResult(const std::string& dir, DirectoryKind kind, Existing existing,
                                bool shared) {
  if (HeldHere(dir)) return LockForWriting(dir, shared, false);
  // Frames inside a directory this process claimed (a run's frames/) were checked with it.
  const bool adopt = kind == DirectoryKind::kFrames &&
                     HeldHere(fs::path(DirectoryKey(dir)).parent_path().string());
  DirectoryLock lock = LockForWriting(dir, shared, adopt);
  if (!lock.held()) return lock;
  const std::string foreign = FirstForeignEntry(dir, kind);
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
  KeepWhenReleased(dir);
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
  if (!HeldHere(dir) && !fs::exists(fs::path(dir) / kLockName, error)) {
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
    if (name.empty() || name[0] != '.' || !IsTemporaryName(name) || !IsDirectoryEntry(entry)) {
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

}  // namespace formation
