#pragma once
// Reading a user's input file (a scene, a robot model, a mesh) whole, refusing what is not an
// ordinary file: a FIFO would block forever and /dev/zero would never end.

#include <cstdint>
#include <string>

namespace formation {

/// The contents of `path`. Throws InputError naming `path` and `what` ("scene file", ...) when
/// it is missing, not a regular file, larger than `max_bytes`, or cannot be read.
std::string ReadInputFile(const std::string& path, const char* what, std::uintmax_t max_bytes);

/// Throws the same InputError as ReadInputFile when `path` is not a readable regular file; for
/// files read as a stream (a run's trajectory.csv).
void CheckInputFile(const std::string& path, const char* what);

}  // namespace formation
