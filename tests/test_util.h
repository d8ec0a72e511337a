#pragma once
// Helpers shared by the test suites: reading files and running the `formation` command.

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace formation::testing {

/// The whole file, bytes as they are ("" when it cannot be read).
inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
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
