#include "common/error.h"

#include <cstdio>
#include <cstdlib>

namespace formation {

void AbortOnFailedDemand(const char* condition, const char* file, int line,
                         const std::string& detail) {
  std::fprintf(stderr, "formation: internal error: %s failed at %s:%d%s%s\n", condition, file, line,
               detail.empty() ? "" : ": ", detail.c_str());
  std::abort();
}

}  // namespace formation
