#include "app/processes.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "common/error.h"

namespace formation {
namespace fs = std::filesystem;

std::string FindProgram(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string paths = path ? path : "/usr/bin:/bin";
  for (size_t start = 0; start <= paths.size();) {
    const size_t end = std::min(paths.find(':', start), paths.size());
    const fs::path candidate = fs::path(paths.substr(start, end - start)) / program;
    if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
    start = end + 1;
  }
  return "";
}

int Spawn(std::vector<std::string> arguments, bool quiet) {
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t child = 0;
  const int started = posix_spawn(&child, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (started != 0) return -1;
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int MakeVideo(const FramesOptions& frames) {
  if (frames.video.empty()) return kExitOk;
  const std::string ffmpeg = FindProgram("ffmpeg");
  if (ffmpeg.empty()) {
    std::fprintf(stderr,
                 "formation: --video %s: ffmpeg is not installed (apt-get install "
                 "ffmpeg); the frames are in %s\n",
                 frames.video.c_str(), frames.directory.c_str());
    return kExitWriteFailed;
  }
  char rate[32];
  std::snprintf(rate, sizeof(rate), "%g", frames.fps);
  const int status = Spawn({ffmpeg, "-y", "-loglevel", "error", "-framerate", rate, "-i",
                            (fs::path(frames.directory) / "frame_%05d.png").string(), "-c:v",
                            "libx264", "-pix_fmt", "yuv420p", frames.video});
  if (status != 0) {
    std::fprintf(stderr, "formation: ffmpeg failed (status %d) making %s\n", status,
                 frames.video.c_str());
    return kExitWriteFailed;
  }
  std::fprintf(stderr, "wrote %s\n", frames.video.c_str());
  return kExitOk;
}

int RunPythonScript(const char* name, const char* source_path,
                    const std::vector<std::string>& arguments, bool quiet) {
  const fs::path python = "/usr/bin/python3";
  if (!fs::exists(python)) {
    throw InputError(std::string(name) +
                     " needs /usr/bin/python3 with matplotlib: apt-get install python3-matplotlib");
  }
  // The script sits next to the executable (copied there by the build), else in the sources.
  fs::path script = FormationExecutable().parent_path() / name;
  if (!fs::exists(script)) script = source_path;
  if (!fs::exists(script)) throw InputError(script.string() + ": script not found");
  std::vector<std::string> argv = {python.string(), script.string()};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  const int status = Spawn(argv, quiet);
  if (status < 0) throw InputError("cannot start " + python.string());
  return status;
}

fs::path FormationExecutable() {
  if (const char* given = std::getenv("FORMATION_EXECUTABLE"); given && *given) return given;
  std::error_code ignored;
  return fs::read_symlink("/proc/self/exe", ignored);
}

std::string Capture(const std::string& command) {
  std::FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) throw InputError("cannot run " + command);
  std::string output;
  char buffer[4096];
  while (size_t n = std::fread(buffer, 1, sizeof(buffer), pipe)) output.append(buffer, n);
  const int status = pclose(pipe);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw InputError(command + " failed: " + output);
  }
  while (!output.empty() && (output.back() == '\n' || output.back() == '\r')) output.pop_back();
  return output;
}

std::string ShellQuoted(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

}  // namespace formation
