#pragma once
// The `formation` command line as a function: main() calls it, and so does the Python front
// end that runs the commands given --python-law (python/formation/_cli.py) with those laws.

#include <map>
#include <string>
#include <vector>

#include "formation/laws.h"

namespace formation {

/// Python laws made by the Python front end for --python-law NAME=FILE.py:CLASS, by NAME.
struct CommandLineLaws {
  std::map<std::string, LawFactory> laws;     ///< one object for every run (run, compare)
  std::map<std::string, LawFactory> per_run;  ///< a copy of it for each run (sweep cases)
  std::vector<LawSchema> entries;  ///< their catalog entries (keys, output), factories aside
};

/// Parses the command line and runs its command; returns the exit code. Without `python`, a
/// command given --python-law runs again in Python (which comes back here with the laws).
int CommandLine(int argc, char** argv, const CommandLineLaws* python = nullptr);

}  // namespace formation
