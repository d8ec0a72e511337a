// Every file of tests/bad_input/ is refused with the message it promises (see its README).

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "test_util.h"

namespace formation {
namespace {

namespace fs = std::filesystem;

struct Case {
  fs::path file;
  std::string backend = "ideal";
  std::vector<std::string> expected;
};

std::vector<Case> Cases() {
  std::vector<Case> cases;
  for (const auto& entry : fs::directory_iterator(fs::path(FORMATION_SOURCE_DIR) / "tests" / "bad_input")) {
    if (entry.path().extension() != ".yaml") continue;
    Case c;
    c.file = entry.path();
    std::ifstream file(entry.path());
    for (std::string line; std::getline(file, line) && line.rfind("# ", 0) == 0;) {
      if (line.rfind("# expect: ", 0) == 0) c.expected.push_back(line.substr(10));
      if (line.rfind("# backend: ", 0) == 0) c.backend = line.substr(11);
    }
    cases.push_back(c);
  }
  std::sort(cases.begin(), cases.end(), [](const Case& a, const Case& b) { return a.file < b.file; });
  return cases;
}

TEST(BadInput, EveryBrokenInputIsRefusedWithItsMessage) {
  const std::vector<Case> cases = Cases();
  EXPECT_GE(cases.size(), 30u);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file.filename().string());
    ASSERT_FALSE(c.expected.empty()) << "a case needs at least one '# expect:' line";
    const fs::path out = fs::path(::testing::TempDir()) / ("bad_" + c.file.stem().string());
    fs::remove_all(out);
    const auto [status, output] = testing::RunFormation(
        "run " + c.file.string() + " --backend " + c.backend + " --out " + out.string());
    EXPECT_EQ(status, 1) << output;
    EXPECT_NE(output.find(c.file.filename().string()), std::string::npos)
        << "the message must name the file:\n" << output;
    for (const std::string& fragment : c.expected) {
      EXPECT_NE(output.find(fragment), std::string::npos)
          << "missing \"" << fragment << "\" in:\n" << output;
    }
    EXPECT_FALSE(fs::exists(out)) << "nothing may be written for bad input";
  }
}

}  // namespace
}  // namespace formation
