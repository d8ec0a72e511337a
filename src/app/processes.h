#pragma once
// The programs `formation` starts: ffmpeg for videos, /usr/bin/python3 for the plotting and
// report scripts, Slurm's sbatch, and itself (Slurm's tasks, --python-law). Private to
// src/app/.

#include <filesystem>
#include <string>
#include <vector>

#include "app/commands.h"

namespace formation {

/// Finds `program` on PATH; "" when it is not there.
std::string FindProgram(const std::string& program);

/// Runs argv[0] with argv and waits; returns its exit status (or -1). `quiet` sends its
/// standard output (not its errors) to /dev/null.
int Spawn(std::vector<std::string> arguments, bool quiet = false);

/// Assembles the frames of `frames` into frames.video with ffmpeg, when asked; the exit code.
int MakeVideo(const FramesOptions& frames);

/// Runs the Python script `name` (next to the executable, else `source_path`) with
/// /usr/bin/python3; returns its exit status. Throws InputError when it cannot be started.
int RunPythonScript(const char* name, const char* source_path,
                    const std::vector<std::string>& arguments, bool quiet = false);

/// Runs `command` through /bin/sh and returns what it printed (standard output and errors,
/// without the last line break). Throws InputError when it cannot start or exits non-zero.
std::string Capture(const std::string& command);

/// `text` quoted for /bin/sh, whatever it holds.
std::string ShellQuoted(const std::string& text);

/// The `formation` executable: this process's, or FORMATION_EXECUTABLE's when the command line
/// runs in Python for --python-law (which sets it), for the scripts beside it and Slurm's tasks.
std::filesystem::path FormationExecutable();

}  // namespace formation
