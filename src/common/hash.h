#pragma once
// A short fingerprint of bytes (scene files in summaries, determinism goldens).

#include <string>

namespace formation {

/// "fnv1a64:" and 16 hex digits of the FNV-1a 64-bit hash of `bytes`.
std::string Fnv1a64(const std::string& bytes);

}  // namespace formation
