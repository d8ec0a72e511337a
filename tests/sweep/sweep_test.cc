// `formation sweep` and `formation collect` end to end: case numbering and seeding, tables
// that are the same bytes however the cases were run, resuming, refusals, broken sweep files,
// and the Slurm round trip.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "common/error.h"
#include "sweep/sweep_file.h"
#include "sweep/sweep_fixtures.h"
#include "test_util.h"

namespace formation {
namespace {
namespace fs = std::filesystem;
using testing::ReadFile;
using testing::RunFormation;

using testing::SmallSweep;
using testing::WriteSweep;

// 2 x 2 grid points x 5 samples of a 3 s ideal run: 20 cases, a few ms each.
const std::string kSmallSweep = SmallSweep(3, 5);

long Lines(const std::string& text) { return std::count(text.begin(), text.end(), '\n'); }

TEST(SweepCases, NumberGridPointsLastKeyFastestThenSamples) {
  const Sweep sweep = LoadSweepFile(WriteSweep("numbering", kSmallSweep).string());
  EXPECT_EQ(sweep.cases, 20);
  EXPECT_EQ(sweep.grid_points, 4);
  EXPECT_EQ(sweep.value_columns(),
            (std::vector<std::string>{"controller.k", "controller.low_speed",
                                      "followers[0].start.theta", "followers[1].start.theta",
                                      "followers[2].start.theta", "leader.start.x"}));
  const SweepCase c = ResolveCase(sweep, 7);  // point 1 (k = 1, hysteresis), sample 2
  EXPECT_EQ(c.grid_point, 1);
  EXPECT_EQ(c.sample, 2);
  EXPECT_EQ(c.values[0], "1");
  EXPECT_EQ(c.values[1], "hysteresis");
  EXPECT_EQ(ResolveCase(sweep, 10).values[0], "4");
  EXPECT_EQ(ResolveCase(sweep, 10).values[1], "paper");
}

TEST(SweepCases, ACaseIsTheSameWhoeverResolvesItAndDrawsAreIndependent) {
  const fs::path file = WriteSweep("seeding", kSmallSweep);
  const Sweep a = LoadSweepFile(file.string());
  const Sweep b = LoadSweepFile(file.string());
  // Resolving case 13 alone, or after others, gives the same values (no shared generator).
  const SweepCase alone = ResolveCase(b, 13);
  for (long c = 0; c < a.cases; ++c) ResolveCase(a, c);
  EXPECT_EQ(ResolveCase(a, 13).values, alone.values);
  // Each follower gets its own draw, and so does each case.
  std::set<std::string> thetas;
  for (long c = 0; c < a.cases; ++c) {
    const SweepCase resolved = ResolveCase(a, c);
    thetas.insert(resolved.values.begin() + 2, resolved.values.begin() + 5);
  }
  EXPECT_EQ(thetas.size(), 60u);
  for (const std::string& theta : thetas) EXPECT_LE(std::abs(std::stod(theta)), 3.14159);
  // Another seed, other draws.
  std::string other = kSmallSweep;
  other.replace(other.find("seed: 3"), 7, "seed: 4");
  EXPECT_NE(ResolveCase(LoadSweepFile(WriteSweep("seeding4", other).string()), 13).values,
            alone.values);
}

TEST(SweepCases, TheResolvedSweepReadsBackToTheSameSweep) {
  const Sweep sweep = LoadSweepFile(WriteSweep("resolved", kSmallSweep).string(),
                                    {ParseSetOption("controller.lambda=4")});
  const fs::path copy = testing::FreshTempDirectory("sweep_resolved_copy");
  fs::create_directories(copy);
  std::ofstream(copy / "sweep.yaml") << ResolvedSweepYaml(sweep);
  const Sweep again = LoadSweepFile((copy / "sweep.yaml").string());
  EXPECT_EQ(ResolvedSweepYaml(again), ResolvedSweepYaml(sweep));
  for (long c : {0L, 9L, 19L})
    EXPECT_EQ(ResolveCase(again, c).values, ResolveCase(sweep, c).values);
}

TEST(Sweep, TablesAreTheSameBytesWhateverTheJobsAndShards) {
  const fs::path file = WriteSweep("identity", kSmallSweep);
  const fs::path root = file.parent_path();
  const auto run = [&](const std::string& dir, const std::string& options) {
    const auto result = RunFormation("sweep " + file.string() + " -q --out " +
                                     (root / dir).string() + " " + options);
    EXPECT_EQ(result.exit_code, 0) << result.output;
  };
  run("one", "--jobs 1");
  run("two", "--jobs 2");
  run("shards", "--shard 2/2 --jobs 1");
  EXPECT_FALSE(fs::exists(root / "shards" / "results.csv")) << "tables before every case was done";
  run("shards", "--shard 1/2 --jobs 2");
  const std::string results = ReadFile(root / "one" / "results.csv");
  EXPECT_EQ(Lines(results), 1 + 20);
  EXPECT_EQ(
      results.rfind("case,backend,controller.k,controller.low_speed,followers[0].start.theta,", 0),
      0u);
  for (const char* dir : {"two", "shards"}) {
    EXPECT_EQ(ReadFile(root / dir / "results.csv"), results) << dir;
    EXPECT_EQ(ReadFile(root / dir / "points.csv"), ReadFile(root / "one" / "points.csv")) << dir;
  }
  EXPECT_EQ(Lines(ReadFile(root / "one" / "points.csv")), 1 + 4);
  // The figures of a two-key grid: metrics against each key and the success heat map.
  if (!testing::SkipWithoutPython()) {
    const auto plot = RunFormation("plot " + (root / "one").string());
    ASSERT_EQ(plot.exit_code, 0) << plot.output;
    for (const char* figure : {"sweep_success.png", "sweep_max_final_error_vs_controller.k.png",
                               "sweep_success_fraction_vs_controller.low_speed.png"}) {
      const std::string png = ReadFile(root / "one" / figure);
      EXPECT_GT(png.size(), 5000u) << figure;
      EXPECT_EQ(png.substr(0, 4), "\x89PNG") << figure;
    }
  }
  // collect rebuilds the same tables from the cases.
  fs::remove(root / "two" / "results.csv");
  const auto collect = RunFormation("collect " + (root / "two").string());
  EXPECT_EQ(collect.exit_code, 0) << collect.output;
  EXPECT_NE(collect.output.find("20 of 20 cases collected (0 missing"), std::string::npos)
      << collect.output;
  EXPECT_EQ(ReadFile(root / "two" / "results.csv"), results);
}

// Four backends: a row per backend and a comparison row per backend after the first, the same
// bytes on any number of jobs and shards. 2 grid points x 2 samples of 1 s.
TEST(Sweep, FourBackendsGiveARowEachAndACompareRowPerBackendTheSameBytesOnAnyJobsAndShards) {
  const fs::path file =
      WriteSweep("three", std::string("backends: [ideal, bullet, ode, mujoco]\n") +
                              "set: {time.duration: 1}\ngrid:\n  controller.k: [1, 4]\n"
                              "random:\n  samples: 2\n  seed: 3\n  draw:\n"
                              "    followers[*].start.theta: {uniform: [-1, 1]}\n");
  const fs::path root = file.parent_path();
  for (const auto& [dir, options] : {std::pair<std::string, std::string>{"one", "--jobs 1"},
                                     {"two", "--jobs 2"},
                                     {"shards", "--shard 2/2 --jobs 1"},
                                     {"shards", "--shard 1/2 --jobs 2"}}) {
    const auto result = RunFormation("sweep " + file.string() + " -q --out " +
                                     (root / dir).string() + " " + options);
    EXPECT_EQ(result.exit_code, 0) << result.output;
  }
  const std::string results = ReadFile(root / "one" / "results.csv");
  // 4 cases x (ideal, bullet, ode, mujoco, compare, compare_ode, compare_mujoco)
  EXPECT_EQ(Lines(results), 1 + 4 * 7);
  for (const char* row : {",ideal,", ",bullet,", ",ode,", ",mujoco,", ",compare,", ",compare_ode,",
                          ",compare_mujoco,"}) {
    EXPECT_NE(results.find(row), std::string::npos) << row;
  }
  EXPECT_EQ(Lines(ReadFile(root / "one" / "points.csv")), 1 + 2 * 7);
  for (const char* dir : {"two", "shards"}) {
    EXPECT_EQ(ReadFile(root / dir / "results.csv"), results) << dir;
    EXPECT_EQ(ReadFile(root / dir / "points.csv"), ReadFile(root / "one" / "points.csv")) << dir;
  }
  EXPECT_TRUE(fs::exists(root / "one" / "cases"));
}

TEST(Sweep, AnInterruptedSweepResumesWithNoCaseLostOrRunTwice) {
  // 60 cases of 20 s: long enough to interrupt in the middle.
  const std::string body = SmallSweep(20, 15);
  const fs::path file = WriteSweep("resume", body);
  const fs::path out = file.parent_path() / "out";
  const fs::path whole = file.parent_path() / "whole";
  {
    testing::BackgroundFormation sweep(
        {"sweep", file.string(), "--jobs", "2", "-q", "--out", out.string()});
    ASSERT_TRUE(sweep.started());
    // Wait for some cases, then interrupt.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    auto done = [&] {
      long count = 0;
      std::error_code ignored;
      for (const auto& entry : fs::directory_iterator(out / "cases", ignored)) {
        count += fs::exists(entry.path() / "row.csv") && entry.path().filename().string()[0] != '.';
      }
      return count;
    };
    while (done() < 5 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    // Stopped before the signal, and seen unfinished, so that the signal lands mid-sweep for
    // certain however fast the machine.
    ASSERT_TRUE(sweep.Pause()) << "the sweep ended before the signal";
    ASSERT_FALSE(fs::exists(out / "results.csv"));
    sweep.Signal(SIGINT);
    sweep.Resume();
    const int status = sweep.Wait();
    ASSERT_TRUE(WIFEXITED(status));
    ASSERT_EQ(WEXITSTATUS(status), 130) << "the sweep was not interrupted in the middle";
    EXPECT_LT(done(), 60);
    EXPECT_FALSE(fs::exists(out / "results.csv"));
  }
  const auto resumed = RunFormation("sweep " + file.string() + " --jobs 2 --out " + out.string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("were done already"), std::string::npos) << resumed.output;
  ASSERT_EQ(
      RunFormation("sweep " + file.string() + " -q --jobs 2 --out " + whole.string()).exit_code, 0);
  EXPECT_EQ(ReadFile(out / "results.csv"), ReadFile(whole / "results.csv"));
  EXPECT_EQ(ReadFile(out / "points.csv"), ReadFile(whole / "points.csv"));
  // No temporary case directory is left behind.
  for (const auto& entry : fs::directory_iterator(out / "cases")) {
    EXPECT_NE(entry.path().filename().string()[0], '.') << entry.path();
  }
}

TEST(Sweep, AChangedSweepIsRefusedWithoutForce) {
  const fs::path file = WriteSweep("changed", kSmallSweep);
  const fs::path out = file.parent_path() / "out";
  ASSERT_EQ(RunFormation("sweep " + file.string() + " -q --out " + out.string()).exit_code, 0);
  const std::string before = ReadFile(out / "results.csv");
  const auto refused = RunFormation("sweep " + file.string() +
                                    " -q --set controller.lambda=3 --out " + out.string());
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.output.find("holds a different sweep"), std::string::npos) << refused.output;
  EXPECT_EQ(ReadFile(out / "results.csv"), before);
  const auto forced = RunFormation("sweep " + file.string() +
                                   " -q --force --set controller.lambda=3 --out " + out.string());
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_NE(ReadFile(out / "results.csv"), before);
}

TEST(Sweep, AFailedCaseIsARowWithItsStatusNotAFailedSweep) {
  const fs::path file = WriteSweep("failing", R"yaml(
set: {time.duration: 3}
grid:
  disturbance.v: ["0", "1e300*t"]
)yaml");
  const fs::path out = file.parent_path() / "out";
  const auto result = RunFormation("sweep " + file.string() + " -q --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::string results = ReadFile(out / "results.csv");
  EXPECT_NE(results.find("\n0,ideal,0,sliding_mode,ok,3000,"), std::string::npos) << results;
  EXPECT_NE(results.find("\n1,ideal,1e300*t,sliding_mode,unstable,"), std::string::npos) << results;
  EXPECT_NE(ReadFile(out / "points.csv").find("\n1,ideal,1e300*t,1,0,"), std::string::npos);
}

TEST(Sweep, BothBackendsAreComparedInAThirdRow) {
  const fs::path file = WriteSweep("both", R"yaml(
backends: [ideal, bullet]
set: {time.duration: 1}
grid:
  controller.k: [2, 4]
outputs: logs
)yaml");
  const fs::path out = file.parent_path() / "out";
  const auto result = RunFormation("sweep " + file.string() + " -q --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::string results = ReadFile(out / "results.csv");
  for (const char* row :
       {"\n0,ideal,2,sliding_mode,ok,1000,", "\n0,bullet,2,sliding_mode,ok,1000,",
        "\n0,compare,2,sliding_mode,ok,1000,", "\n1,compare,4,sliding_mode,ok,1000,"}) {
    EXPECT_NE(results.find(row), std::string::npos) << row << " in\n" << results;
  }
  for (const char* file_name : {"comparison.json", "ideal/summary.json", "bullet/trajectory.csv",
                                "bullet/tracker.csv", "ideal/scene.yaml"}) {
    EXPECT_TRUE(fs::exists(out / "cases" / "1" / file_name)) << file_name;
  }
  EXPECT_NE(ReadFile(out / "cases" / "1" / "ideal" / "scene.yaml").find("k: 4,"),
            std::string::npos);
}

TEST(Sweep, DryRunPrintsTheCasesAndWritesNothing) {
  const fs::path file = WriteSweep("dry", kSmallSweep);
  const fs::path out = file.parent_path() / "out";
  const auto result = RunFormation("sweep " + file.string() + " --dry-run --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("20 cases (4 grid points x 5 samples)"), std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("case 0: controller.k=1 controller.low_speed=paper"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(out));
}

// A fresh directory holding sweeps/NAME.yaml on the ideal backend only, as NAME.yaml (its
// scene path made absolute).
fs::path IdealHalfOfShippedSweep(const std::string& name) {
  std::ifstream in(fs::path(FORMATION_SOURCE_DIR) / "sweeps" / (name + ".yaml"));
  std::stringstream text;
  text << in.rdbuf();
  std::string body = text.str();
  const size_t backends = body.find("backends: [");
  body.replace(backends, body.find(']', backends) + 1 - backends, "backends: [ideal]");
  body.replace(body.find("../scenes/"), 10, std::string(FORMATION_SOURCE_DIR) + "/scenes/");
  const fs::path dir = testing::FreshTempDirectory("sweep_" + name);
  fs::create_directories(dir);
  std::ofstream(dir / (name + ".yaml")) << body;
  return dir;
}

TEST(Sweep, OnTheIdealModelTheLawHoldsTheFormationWhenTheGainExceedsTheDisturbance) {
  // The shipped disturbance study on the ideal backend only (the README's claim): with
  // d = amp·sin t on both channels, success exactly when k > amp, except where the limited
  // scene's speed limit caps the law (k = 8, amp = 4).
  const fs::path dir = IdealHalfOfShippedSweep("disturbance_robustness");
  const auto result = RunFormation("sweep " + (dir / "disturbance_robustness.yaml").string() +
                                   " -q --out " + (dir / "out").string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  std::ifstream points(dir / "out" / "points.csv");
  std::string line;
  std::getline(points, line);
  int rows = 0;
  while (std::getline(points, line)) {
    std::stringstream fields(line);
    std::string point, backend, k, amp, samples, success;
    std::getline(fields, point, ','), std::getline(fields, backend, ','),
        std::getline(fields, k, ',');
    std::getline(fields, amp, ','), std::getline(fields, samples, ','),
        std::getline(fields, success, ',');
    const bool expected = std::stod(amp) < std::stod(k) && !(k == "8" && amp == "4.0");
    EXPECT_EQ(success, expected ? "1" : "0") << "k = " << k << ", amp = " << amp;
    ++rows;
  }
  EXPECT_EQ(rows, 20);
  // A case that ran to the end with robots off their slots says which, in its row's message;
  // one whose formation held says nothing there.
  // (The message is the last field, quoted: the fields before it hold no comma.)
  std::istringstream results(ReadFile(dir / "out" / "results.csv"));
  std::getline(results, line);
  std::vector<std::string> header;
  for (std::stringstream names(line); std::getline(names, header.emplace_back(), ',');) {
  }
  const size_t final_error =
      std::find(header.begin(), header.end(), "max_final_error") - header.begin();
  ASSERT_LT(final_error, header.size());
  int unsettled_rows = 0;
  while (std::getline(results, line)) {
    std::stringstream fields(line);
    std::string field;
    for (size_t i = 0; i <= final_error; ++i) std::getline(fields, field, ',');
    const bool held = std::stod(field) < 0.05;
    EXPECT_EQ(line.find(" of 4 robots settled within 5 cm (not ") == std::string::npos, held)
        << line;
    unsettled_rows += !held;
  }
  EXPECT_GT(unsettled_rows, 0);
}

TEST(Sweep, OnTheIdealModelThePapersLawHoldsWhereTheBaselineDoesNot) {
  // The shipped law study on the ideal backend only (docs/studies.md): the sliding-mode law
  // succeeds everywhere but k = 2 at amp = 2; Kanayama's law only undisturbed, and at the
  // largest gains with amp = 0.5.
  const fs::path dir = IdealHalfOfShippedSweep("law_robustness");
  const auto result = RunFormation("sweep " + (dir / "law_robustness.yaml").string() +
                                   " -q --out " + (dir / "out").string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  std::ifstream points(dir / "out" / "points.csv");
  std::string line;
  std::getline(points, line);
  ASSERT_EQ(line.rfind("point,backend,which_law,scale,amp,samples,success_fraction,", 0), 0u)
      << line;
  int rows = 0;
  while (std::getline(points, line)) {
    std::stringstream fields(line);
    std::string point, backend, law, scale, amp, samples, success;
    for (std::string* field : {&point, &backend, &law, &scale, &amp, &samples, &success}) {
      std::getline(fields, *field, ',');
    }
    const bool expected = law == "sliding_mode" ? !(scale == "0.5" && amp == "2.0")
                                                : amp == "0.0" || (scale == "2" && amp == "0.5");
    EXPECT_EQ(success, expected ? "1" : "0") << law << ", scale " << scale << ", amp " << amp;
    ++rows;
  }
  EXPECT_EQ(rows, 24);
}

// The rows of DIR/out/results.csv as maps from column name to text.
std::vector<std::map<std::string, std::string>> ResultRows(const fs::path& dir) {
  std::istringstream results(ReadFile(dir / "out" / "results.csv"));
  std::string line;
  std::getline(results, line);
  std::vector<std::string> header;
  for (std::stringstream names(line); std::getline(names, header.emplace_back(), ',');) {
  }
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(results, line)) {
    std::stringstream fields(line);
    auto& row = rows.emplace_back();
    for (const std::string& name : header) std::getline(fields, row[name], ',');
  }
  return rows;
}

TEST(Sweep, OnTheIdealModelTheThreeLawsHoldTheSquareUpToTheirOwnAmplitudes) {
  // The shipped three-law study on the ideal backend (docs/studies.md, "Three laws"): the
  // followers within 5 cm of their slots at the end up to amp = 2 under the paper's law, 0.5
  // under lpsi and 0.25 under kanayama; the errors of the two laws that know nothing of the
  // disturbance grow with it.
  const fs::path dir = IdealHalfOfShippedSweep("three_laws_robustness");
  const auto result = RunFormation("sweep " + (dir / "three_laws_robustness.yaml").string() +
                                   " -q --out " + (dir / "out").string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto rows = ResultRows(dir);
  ASSERT_EQ(rows.size(), 15u);
  const std::map<std::string, double> holds_up_to = {
      {"sliding_mode", 2.0}, {"lpsi", 0.5}, {"kanayama", 0.25}};
  for (const auto& row : rows) {
    const std::string& law = row.at("follower_law");
    const double amp = std::stod(row.at("amp")), error = std::stod(row.at("max_final_error"));
    EXPECT_EQ(row.at("status"), "ok");
    EXPECT_EQ(error < 0.05, amp <= holds_up_to.at(law)) << law << ", amp " << amp << ": " << error;
  }
}

TEST(Sweep, AStringOfFollowersHoldsToDepthThreeUnderThePapersLawAndItsLeverArmBreaksIt) {
  // The shipped string study on the ideal backend (docs/studies.md, "Strings"): RMS error per
  // depth of followers of followers, 1 m apart.
  const fs::path dir = IdealHalfOfShippedSweep("strings");
  const auto result = RunFormation("sweep " + (dir / "strings.yaml").string() + " -q --out " +
                                   (dir / "out").string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto rows = ResultRows(dir);
  ASSERT_EQ(rows.size(), 3u);
  const auto rms = [](const std::map<std::string, std::string>& row, int depth) {
    return std::stod(row.at("r" + std::to_string(depth) + ".rms_error_last25"));
  };
  for (const auto& row : rows) {
    const std::string& law = row.at("follower_law");
    if (law == "sliding_mode") {
      for (int depth = 0; depth <= 3; ++depth) EXPECT_LT(rms(row, depth), 0.05) << depth;
      EXPECT_GT(std::max(rms(row, 4), rms(row, 5)), 1.0);
    } else if (law == "kanayama") {
      // Gradually: every depth worse than the one before it to depth 6, none beyond 1 m.
      for (int depth = 1; depth <= 6; ++depth) EXPECT_GT(rms(row, depth), rms(row, depth - 1));
      for (int depth = 0; depth <= 8; ++depth) EXPECT_LT(rms(row, depth), 1.0) << depth;
    } else {
      EXPECT_EQ(law, "lpsi");
      for (int depth = 0; depth <= 2; ++depth) EXPECT_LT(rms(row, depth), 0.05) << depth;
      EXPECT_GT(rms(row, 5), 1.0);
    }
  }
  // The lever arm: a quarter of the distance holds the whole string under the paper's law.
  const auto short_arm =
      RunFormation("run " + std::string(FORMATION_SOURCE_DIR) + "/scenes/string_8.yaml " +
                   "--set 'followers[*].distance=0.25' -q --out " + (dir / "short").string());
  ASSERT_EQ(short_arm.exit_code, 0) << short_arm.output;
  const std::string summary = ReadFile(dir / "short" / "summary.json");
  EXPECT_NE(summary.find("\"settled\": \"all 9 robots settled within 5 cm\""), std::string::npos)
      << summary;
}

struct BadSweep {
  fs::path file;
  std::vector<std::string> expected;
};

TEST(Sweep, EveryBrokenSweepFileIsRefusedWithItsMessage) {
  std::vector<BadSweep> cases;
  for (const auto& entry :
       fs::directory_iterator(fs::path(FORMATION_SOURCE_DIR) / "tests" / "bad_sweeps")) {
    if (entry.path().extension() != ".yaml") continue;
    BadSweep c{entry.path(), {}};
    std::ifstream in(entry.path());
    for (std::string line; std::getline(in, line) && line.rfind("# ", 0) == 0;) {
      if (line.rfind("# expect: ", 0) == 0) c.expected.push_back(line.substr(10));
    }
    cases.push_back(c);
  }
  EXPECT_GE(cases.size(), 15u);
  for (const BadSweep& c : cases) {
    SCOPED_TRACE(c.file.filename().string());
    ASSERT_FALSE(c.expected.empty());
    const fs::path out = testing::FreshTempDirectory("bad_sweep_" + c.file.stem().string());
    const auto result = RunFormation("sweep " + c.file.string() + " --out " + out.string());
    EXPECT_EQ(result.exit_code, 1) << result.output;
    EXPECT_NE(result.output.find(c.file.filename().string()), std::string::npos) << result.output;
    for (const std::string& fragment : c.expected) {
      EXPECT_NE(result.output.find(fragment), std::string::npos)
          << "missing \"" << fragment << "\" in:\n"
          << result.output;
    }
    EXPECT_FALSE(fs::exists(out)) << "nothing may be written for a broken sweep";
  }
}

}  // namespace
}  // namespace formation
