#include "common/error.h"

#include <cstdio>
#include <cstdlib>

namespace formation {

namespace {

// Control characters written as escapes, so that a message never moves the terminal's cursor,
// clears it or ends a line where the text did not.
std::string Escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (byte < 0x20 || byte == 0x7f) {
      char escape[8];
      std::snprintf(escape, sizeof(escape), "\\x%02x", byte);
      out += escape;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

std::string Quoted(const std::string& value) {
  constexpr size_t kShown = 80, kKept = 60;
  if (value.size() <= kShown) return "\"" + Escaped(value) + "\"";
  return "\"" + Escaped(value.substr(0, kKept)) + "...\" (" + std::to_string(value.size()) +
         " characters)";
}

void AbortOnFailedDemand(const char* condition, const char* file, int line,
                         const std::string& detail) {
  std::fprintf(stderr, "formation: internal error: %s failed at %s:%d%s%s\n", condition, file, line,
               detail.empty() ? "" : ": ", detail.c_str());
  std::abort();
}

}  // namespace formation
