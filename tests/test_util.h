#pragma once
// Helpers shared by the test suites: reading files and running the `formation` command.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace formation::testing {

/// An empty path under the test temporary directory (whatever an earlier run left there is
/// removed), for a test's run or frames directory.
inline std::filesystem::path FreshTempDirectory(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / name;
  std::filesystem::remove_all(dir);
  return dir;
}

/// The whole file, bytes as they are. A file that cannot be read fails the test (and reads as
/// ""), so that two missing files never compare equal.
inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    ADD_FAILURE() << "cannot read " << path;
    return "";
  }
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

/// A CSV file read as text cells: the header's names and each row's cells (an empty cell is "").
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  /// Index of the column `name`; fails the test (and returns 0) when there is none.
  size_t Column(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

inline CsvTable ReadCsv(const std::filesystem::path& path) {
  const auto split = [](const std::string& line) {
    std::vector<std::string> cells(1);
    for (const char c : line) {
      if (c == ',') {
        cells.emplace_back();
      } else {
        cells.back() += c;
      }
    }
    return cells;
  };
  CsvTable table;
  std::istringstream lines(ReadFile(path));
  std::string line;
  if (std::getline(lines, line)) table.header = split(line);
  while (std::getline(lines, line)) {
    table.rows.push_back(split(line));
    EXPECT_EQ(table.rows.back().size(), table.header.size()) << path << ": " << line;
  }
  return table;
}

/// True when /usr/bin/python3 is missing, so the calling test should skip; under CI (CI=true)
/// a missing interpreter fails the test instead, since a skip would count as a pass.
inline bool SkipWithoutPython() {
  if (std::filesystem::exists("/usr/bin/python3")) return false;
  const char* ci = std::getenv("CI");
  if (ci != nullptr && std::string(ci) == "true") {
    ADD_FAILURE() << "CI=true but /usr/bin/python3 is missing: the cross-checks cannot run";
  }
  return true;
}

/// What a `formation` command printed (stdout and stderr) and its exit status.
struct CommandResult {
  int exit_code = -1;
  std::string output;
};

/// Runs `formation ARGUMENTS` through the shell, with `environment` (e.g. "LP_NUM_THREADS=1")
/// before it.
inline CommandResult RunFormation(const std::string& arguments,
                                  const std::string& environment = "") {
  const std::string command =
      environment + " " + std::string(FORMATION_BINARY) + " " + arguments + " 2>&1";
  CommandResult result;
  std::FILE* pipe = popen(command.c_str(), "r");
  char buffer[4096];
  while (size_t n = std::fread(buffer, 1, sizeof(buffer), pipe)) result.output.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

}  // namespace formation::testing

#include <signal.h>
#include <spawn.h>
#include <unistd.h>

#include <chrono>
#include <thread>
#include <vector>

extern char** environ;

namespace formation::testing {

/// `formation ARGUMENTS...` started in the background, for sending it signals.
class BackgroundFormation {
 public:
  /// `shell_prefix` (e.g. "ulimit -f 64;") runs in /bin/sh before `exec formation`;
  /// `launcher` (e.g. "nohup") is a program that execs formation in turn.
  explicit BackgroundFormation(const std::vector<std::string>& arguments,
                               const std::string& shell_prefix = "",
                               const std::string& launcher = "") {
    std::string command =
        shell_prefix + " exec " + launcher + " " + std::string(FORMATION_BINARY);
    for (const std::string& argument : arguments) command += " '" + argument + "'";
    std::string shell = "/bin/sh", dash_c = "-c";
    char* argv[] = {shell.data(), dash_c.data(), command.data(), nullptr};
    if (posix_spawn(&pid_, argv[0], nullptr, nullptr, argv, environ) != 0) pid_ = -1;
  }
  ~BackgroundFormation() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGKILL);
      Wait();
    }
  }
  BackgroundFormation(const BackgroundFormation&) = delete;
  BackgroundFormation& operator=(const BackgroundFormation&) = delete;

  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  void Signal(int signal) const { kill(pid_, signal); }
  /// Waits for the process; its raw wait status.
  int Wait() {
    if (!reaped_) waitpid(pid_, &status_, 0);
    reaped_ = true;
    return status_;
  }
  /// Stops the process (SIGSTOP) and waits until it is stopped: true, or false if it ended
  /// first. What a test sees while it is stopped is the moment a signal sent now lands.
  bool Pause() {
    if (reaped_) return false;
    kill(pid_, SIGSTOP);
    int status = 0;
    if (waitpid(pid_, &status, WUNTRACED) != pid_) return false;
    if (WIFSTOPPED(status)) return true;
    status_ = status;
    reaped_ = true;
    return false;
  }
  /// Lets a paused process go on; signals sent while it was stopped arrive first.
  void Resume() const { kill(pid_, SIGCONT); }
  /// True once the process has ended (it is then reaped); false while it runs.
  bool Ended() {
    if (!reaped_ && waitpid(pid_, &status_, WNOHANG) == pid_) reaped_ = true;
    return reaped_;
  }
  /// True once `path` holds at least `bytes` bytes, false if the process ended first or
  /// `timeout` passed (polls; no fixed sleeps, so slow sanitizer builds pass too).
  bool WaitForFile(const std::filesystem::path& path, std::uintmax_t bytes,
                   std::chrono::seconds timeout = std::chrono::seconds(120)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      std::error_code error;
      const std::uintmax_t size = std::filesystem::file_size(path, error);
      if (!error && size >= bytes) return true;
      if (waitpid(pid_, &status_, WNOHANG) == pid_) {
        reaped_ = true;
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }

 private:
  pid_t pid_ = -1;
  int status_ = 0;
  bool reaped_ = false;
};

/// Polls `done` every 2 ms until it is true (returns true) or `timeout` passes (false). For
/// waits on another process, which has no fixed length on a loaded or slow machine.
template <typename Predicate>
bool WaitUntil(Predicate done, std::chrono::seconds timeout = std::chrono::seconds(300)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

/// The shell prefix that makes a BackgroundFormation pause at `point` (src/common/test_hold.h)
/// until `path` is removed.
inline std::string HoldAt(const std::string& point, const std::filesystem::path& path) {
  return "FORMATION_TEST_HOLD='" + point + ":" + path.string() + "'; export FORMATION_TEST_HOLD;";
}

}  // namespace formation::testing
