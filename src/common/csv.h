#pragma once
// CSV fields as the tables formation writes them (results.csv, points.csv): one field per value,
// quoted only when it must be.

#include <string>
#include <vector>

namespace formation {

/// `text` as one field: in double quotes (quotes doubled, line breaks made spaces) when it
/// holds a comma, a quote or a line break; as it is otherwise.
std::string CsvField(const std::string& text);

/// The fields of one line, quoted fields unquoted.
std::vector<std::string> SplitCsvLine(const std::string& line);

}  // namespace formation
