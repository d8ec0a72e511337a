#pragma once
// Shortest text that reads back as exactly the same double (std::to_chars), used by every
// writer so that CSV, JSON and resolved scenes round-trip.

#include <string>

namespace formation {

/// Appends the shortest round-trip representation of `value` to `out`. Non-finite values are
/// written as "nan", "inf" or "-inf".
void AppendNumber(double value, std::string* out);

/// The shortest round-trip representation of `value`.
std::string FormatNumber(double value);

}  // namespace formation
