#pragma once
// Text for files and messages: the shortest text that reads back as exactly the same double
// (std::to_chars), used by every writer so that CSV, JSON and resolved scenes round-trip; and
// short lists of names.

#include <string>
#include <vector>

namespace formation {

/// Appends the shortest round-trip representation of `value` to `out`. Non-finite values are
/// written as "nan", "inf" or "-inf".
void AppendNumber(double value, std::string* out);

/// The shortest round-trip representation of `value`.
std::string FormatNumber(double value);

/// A time for a message, e.g. "16.144": nine significant digits, so that the k·dt noise of a
/// sample time (16.144000000000002) does not show.
std::string FormatTime(double seconds);

/// `text` as a JSON string literal, quotes and escapes included.
std::string JsonString(const std::string& text);

/// "a, b, c, d and 7 more": the first `listed` names, then a count, so that a message about
/// many robots stays one line.
std::string NameList(const std::vector<std::string>& names, size_t listed = 4);

}  // namespace formation
