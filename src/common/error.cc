#include "common/error.h"

#include <cstdio>
#include <cstdlib>

namespace formation {

std::string Quoted(const std::string& value) {
  constexpr size_t kShown = 80, kKept = 60;
  if (value.size() <= kShown) return "\"" + value + "\"";
  return "\"" + value.substr(0, kKept) + "...\" (" + std::to_string(value.size()) + " characters)";
}

void AbortOnFailedDemand(const char* condition, const char* file, int line,
                         const std::string& detail) {
  std::fprintf(stderr, "formation: internal error: %s failed at %s:%d%s%s\n", condition, file, line,
               detail.empty() ? "" : ": ", detail.c_str());
  std::abort();
}

}  // namespace formation
