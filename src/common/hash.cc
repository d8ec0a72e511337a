#include "common/hash.h"

#include <cstdint>
#include <cstdio>

namespace formation {

std::string Fnv1a64(const std::string& bytes) {
  // FNV-1a: enough to tell files apart, dependency-free; not a cryptographic hash.
  std::uint64_t hash = 14695981039346656037ull;
  for (const unsigned char c : bytes) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  char text[17];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(hash));
  return std::string("fnv1a64:") + text;
}

}  // namespace formation
