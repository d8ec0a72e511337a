#include "common/number_format.h"

#include <algorithm>
#include <charconv>
#include <cstdio>

namespace formation {

void AppendNumber(double value, std::string* out) {
  // Adding zero turns −0 into +0, which reads better and compares equal; a NaN's sign means
  // nothing.
  value += 0.0;
  if (value != value) {
    out->append("nan");
    return;
  }
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, static_cast<size_t>(result.ptr - buffer));
}

std::string FormatNumber(double value) {
  std::string text;
  AppendNumber(value, &text);
  return text;
}

std::string FormatTime(double seconds) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.9g", seconds);
  return text;
}

std::string JsonString(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char escaped[8];
          std::snprintf(escaped, sizeof(escaped), "\\u%04x", c);
          out += escaped;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string NameList(const std::vector<std::string>& names, size_t listed) {
  std::string list;
  for (size_t i = 0; i < std::min(names.size(), listed); ++i) list += (i ? ", " : "") + names[i];
  if (names.size() > listed) list += " and " + std::to_string(names.size() - listed) + " more";
  return list;
}

}  // namespace formation
