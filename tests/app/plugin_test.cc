// C++ plug-in laws through the command line: the kanayama baseline written again against the
// SDK (examples/plugin_law) gives the built-in law's trajectory to the bit, on mixed laws, a
// chain and a delayed link; a plug-in's keys are checked like any law's; a plug-in that throws
// ends its run with status error; what is not a plug-in is refused with the path and dlerror.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>
#include <string>

#include "test_util.h"

namespace formation {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::RunFormation;

const std::string kSource = FORMATION_SOURCE_DIR;

fs::path Fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("formation_plugin_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A formation whose f1 (and f3, which follows it) run `law`, with a delayed link and the
// paper's law on f2.
std::string MixedScene(const fs::path& dir, const std::string& law) {
  const fs::path file = dir / (law + ".yaml");
  std::ofstream(file) << "name: mixed\ntime: {duration: 8, dt: 0.001, log_every: 0.01}\n"
                         "controller: {law: kanayama, v_max: 3, omega_max: 20}\n"
                         "disturbance: {v: \"0.3*sin(t)\", theta: \"0.3*sin(t)\"}\n"
                         "communication: {delay: 0.02}\n"
                         "leader: {name: leader, start: {x: 4, y: 1, v: 0.5, theta: 0.78},\n"
                         "         path: {x: \"-5*sin(t/5)\", y: \"t/5\"}}\n"
                         "followers:\n"
                         "  - {name: f1, distance: 1.4, angle: 0.78, controller: {law: " +
                             law +
                             ", k_x: 2.5},\n"
                             "     start: {x: 2, y: 0, v: 0.6, theta: 0.1}}\n"
                             "  - {name: f2, distance: 1.4, angle: -0.78,\n"
                             "     controller: {law: sliding_mode, lambda: 5, k: 4},\n"
                             "     start: {x: 4, y: -3, v: 0.1, theta: -0.2}}\n"
                             "  - {name: f3, follows: f1, distance: 1, angle: 0,\n"
                             "     controller: {law: " +
                             law + "}, start: {x: 1, y: -1, v: 0.3, theta: -0.3}}\n";
  return file.string();
}

TEST(Plugin, TheBaselineWrittenAsAPluginIsTheBuiltInLawToTheBit) {
  const fs::path dir = Fresh("baseline");
  const std::string plugin = FORMATION_KANAYAMA_PLUGIN;
  const auto built_in =
      RunFormation("run " + MixedScene(dir, "kanayama") + " -q --out " + (dir / "a").string());
  ASSERT_EQ(built_in.exit_code, 0) << built_in.output;
  const auto mine = RunFormation("run " + MixedScene(dir, "kanayama_plugin") + " -q --out " +
                                 (dir / "b").string() + " --plugin " + plugin);
  ASSERT_EQ(mine.exit_code, 0) << mine.output;
  const std::string a = ReadFile(dir / "a" / "trajectory.csv");
  ASSERT_GT(a.size(), 100000u);
  EXPECT_EQ(a, ReadFile(dir / "b" / "trajectory.csv"));
  EXPECT_NE(ReadFile(dir / "b" / "summary.json").find("\"law\": \"kanayama_plugin\""),
            std::string::npos);
  // The resolved scene names the plug-in's law and keys; render draws it without the plug-in.
  const std::string resolved = ReadFile(dir / "b" / "scene.yaml");
  EXPECT_NE(resolved.find("controller: {law: kanayama_plugin, k_x: 2.5, k_y: 4, k_theta: 4,"),
            std::string::npos)
      << resolved;
  const auto render = RunFormation("render " + (dir / "b").string() +
                                   " --size 160x90 --fps 1 -q");
  EXPECT_EQ(render.exit_code, 0) << render.output;
  // Running it again needs the plug-in, and says so.
  const auto again = RunFormation("run " + (dir / "b" / "scene.yaml").string() + " -q --out " +
                                  (dir / "c").string());
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.output.find("unknown law; available: sliding_mode, kanayama, lpsi (a Python law is "
                              "given with laws={...}, a C++ plug-in with --plugin)"),
            std::string::npos)
      << again.output;
}

TEST(Plugin, APluginsKeysAreCheckedAndListed) {
  const fs::path dir = Fresh("keys");
  const std::string plugin = FORMATION_PURE_PURSUIT_PLUGIN;
  const std::string scene = kSource + "/scenes/baseline_square.yaml";
  const auto ok = RunFormation("run " + scene + " --duration 5 -q --out " + (dir / "a").string() +
                               " --plugin " + plugin + " --set controller.law=pure_pursuit" +
                               " --set controller.lookahead=0.2");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ReadFile(dir / "a" / "scene.yaml").find("lookahead: 0.2"), std::string::npos);
  const auto bad = RunFormation("validate " + scene + " --plugin " + plugin +
                                " --set controller.law=pure_pursuit --set controller.k_v=-1");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("--set controller.k_v=-1: controller.k_v: = -1. Violated "
                            "constraint: k_v in [0, 1e6] 1/s"),
            std::string::npos)
      << bad.output;
  const auto help = RunFormation("run --help --plugin " + plugin);
  EXPECT_NE(help.output.find("--plugin"), std::string::npos);
}

TEST(Plugin, APluginThatThrowsEndsItsRunWithStatusErrorAndTheLogSoFar) {
  const fs::path dir = Fresh("throwing");
  const auto result = RunFormation(
      "run " + kSource + "/scenes/paper_square.yaml --duration 2 -q --out " +
      (dir / "a").string() + " --plugin " + FORMATION_THROWING_PLUGIN +
      " --set followers[0].controller.law=throwing --set followers[0].controller.lambda=5");
  // lambda is the paper's law's key: f1 runs another law now.
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("is a key of law sliding_mode, not of law throwing"),
            std::string::npos)
      << result.output;
  const auto run = RunFormation("run " + kSource + "/scenes/baseline_square.yaml --duration 2 -q"
                                " --out " + (dir / "b").string() + " --plugin " +
                                FORMATION_THROWING_PLUGIN +
                                " --set followers[1].controller.law=throwing");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  const std::string summary = ReadFile(dir / "b" / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"error\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("law throwing failed at t = 0.5 s: the plug-in gave up"),
            std::string::npos)
      << summary;
  EXPECT_FALSE(fs::exists(dir / "b" / "unfinished.json"));
  // 50 samples of 4 robots before t = 0.5 s, and the header.
  const std::string log = ReadFile(dir / "b" / "trajectory.csv");
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1 + 4 * 50);
}

TEST(Plugin, APluginThatThrowsSomethingNotAnExceptionIsTheRunsErrorNotACrash) {
  const fs::path dir = Fresh("throwing_anything");
  const auto run = RunFormation("run " + kSource + "/scenes/baseline_square.yaml --duration 2 -q"
                                " --out " + (dir / "b").string() + " --plugin " +
                                FORMATION_THROWING_ANYTHING_PLUGIN +
                                " --set followers[1].controller.law=throws_an_int");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  const std::string summary = ReadFile(dir / "b" / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"error\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("law throws_an_int failed at t = 0.5 s: it threw something that is "
                         "not a std::exception"),
            std::string::npos)
      << summary;
  EXPECT_FALSE(fs::exists(dir / "b" / "unfinished.json"));
  const std::string log = ReadFile(dir / "b" / "trajectory.csv");
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1 + 4 * 50);
}

TEST(Plugin, TwoPluginsWithOneLawNameAreRefusedAndEachRunNamesItsLibrary) {
  const fs::path dir = Fresh("provenance");
  const std::string first = FORMATION_THROWING_PLUGIN, second = FORMATION_THROWING_AGAIN_PLUGIN;
  const auto both = RunFormation("run " + kSource + "/scenes/baseline_square.yaml -q --out " +
                                 (dir / "both").string() + " --plugin " + first + " --plugin " +
                                 second);
  EXPECT_EQ(both.exit_code, 1) << both.output;
  EXPECT_NE(both.output.find("--plugin " + second + ": law \"throwing\" is already defined by "
                             "--plugin " + first),
            std::string::npos)
      << both.output;
  EXPECT_FALSE(fs::exists(dir / "both"));
  // One of them: the run's summary and resolved scene say which library the law came from.
  const auto one = RunFormation("run " + kSource + "/scenes/baseline_square.yaml --duration 0.2"
                                " -q --out " + (dir / "one").string() + " --plugin " + second +
                                " --set followers[1].controller.law=throwing");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const std::string summary = ReadFile(dir / "one" / "summary.json");
  EXPECT_NE(summary.find("\"laws\": {\"kanayama\": \"built in\", \"throwing\": \"--plugin " +
                         second + "\"}"),
            std::string::npos)
      << summary;
  EXPECT_NE(ReadFile(dir / "one" / "scene.yaml").find("\n# Law throwing from --plugin " + second +
                                                      "\n"),
            std::string::npos);
}

TEST(Plugin, ASweepRunsAPluginLawBesideTheBuiltInOne) {
  const fs::path dir = Fresh("sweep");
  std::ofstream(dir / "laws.yaml") << "scene: " << kSource
                                   << "/scenes/baseline_square.yaml\nset: {time.duration: 2}\n"
                                      "grid:\n  controller.law: [kanayama, kanayama_plugin]\n";
  const std::string sweep = "sweep " + (dir / "laws.yaml").string() + " -q --out " +
                            (dir / "out").string();
  const auto refused = RunFormation(sweep);
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.output.find("unknown law"), std::string::npos) << refused.output;
  const auto result = RunFormation(sweep + " --plugin " + FORMATION_KANAYAMA_PLUGIN);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::string results = ReadFile(dir / "out" / "results.csv");
  // The two rows, after "case,backend,controller.law,law,status,steps,", are the same numbers.
  std::vector<std::string> rows;
  std::stringstream lines(results);
  for (std::string line; std::getline(lines, line);) rows.push_back(line);
  ASSERT_EQ(rows.size(), 3u) << results;
  const auto numbers = [](const std::string& row) {
    size_t at = 0;
    for (int comma = 0; comma < 6; ++comma) at = row.find(',', at) + 1;
    return row.substr(at);
  };
  EXPECT_NE(rows[1].find(",kanayama,kanayama,ok,"), std::string::npos) << rows[1];
  EXPECT_NE(rows[2].find(",kanayama_plugin,kanayama_plugin,ok,"), std::string::npos) << rows[2];
  EXPECT_EQ(numbers(rows[1]), numbers(rows[2]));
}

TEST(Plugin, WhatIsNotAPluginIsRefusedWithThePathAndDlerror) {
  const fs::path dir = Fresh("refused");
  const std::string scene = kSource + "/scenes/paper_square.yaml";
  const auto missing = RunFormation("validate " + scene + " --plugin " + (dir / "no.so").string());
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.output.find("--plugin " + (dir / "no.so").string() + ": cannot load it: " +
                                (dir / "no.so").string() +
                                ": cannot open shared object file: No such file or directory"),
            std::string::npos)
      << missing.output;
  const auto empty = RunFormation("validate " + scene + " --plugin ''");
  EXPECT_EQ(empty.exit_code, 1);
  EXPECT_NE(empty.output.find("--plugin \"\": no file named"), std::string::npos) << empty.output;
  EXPECT_EQ(empty.output.find("Is a directory"), std::string::npos) << empty.output;
  std::ofstream(dir / "text.so") << std::string(4096, 'x');
  const auto text = RunFormation("validate " + scene + " --plugin " + (dir / "text.so").string());
  EXPECT_EQ(text.exit_code, 1);
  EXPECT_NE(text.output.find("text.so: cannot load it: "), std::string::npos) << text.output;
  EXPECT_NE(text.output.find("invalid ELF header"), std::string::npos) << text.output;
  const auto other =
      RunFormation("validate " + scene + " --plugin " + std::string(FORMATION_NO_ENTRY_PLUGIN));
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_NE(other.output.find("not a formation law plug-in (no formation_law_plugin_v1, which "
                              "FORMATION_REGISTER_LAW defines)"),
            std::string::npos)
      << other.output;
}

// A plug-in built against an older law API is refused, saying to rebuild it.
TEST(Plugin, APluginOfAnOlderLawApiIsToldToRebuild) {
  const auto old = RunFormation("validate " + kSource + "/scenes/paper_square.yaml --plugin " +
                                std::string(FORMATION_OLD_API_PLUGIN));
  EXPECT_EQ(old.exit_code, 1);
  EXPECT_NE(old.output.find("law \"old_law\" was built for law API 1; this formation has 2: "
                            "rebuild it against this formation's formation/law_api.h"),
            std::string::npos)
      << old.output;
}

// FORMATION_REGISTER_TURN_RATE_LAW: the seam makes θc = θ + ω_c/λθ of the plug-in's ω_c, so
// a robot standing still turns (ω_c/λθ)(1 − e^(−λθ dt)) per step without disturbance.
TEST(Plugin, ATurnRatePluginTurnsAtItsRate) {
  const fs::path dir = Fresh("turn_rate");
  const fs::path scene = dir / "spin.yaml";
  std::ofstream(scene) << "name: spin\ntime: {duration: 2, dt: 0.001, log_every: 0.5}\n"
                          "controller: {law: spin, rate: 0.8}\n"
                          "leader: {name: l, start: {x: 0, y: 0, v: 0, theta: 0.1},"
                          " path: {x: \"t\", y: \"0\"}}\n"
                          "followers: [{name: a, distance: 1, angle: 0, start: {x: -1, y: 0, v: "
                          "0, theta: -0.3}}]\n";
  const auto run = RunFormation("run " + scene.string() + " -q --out " + (dir / "run").string() +
                                " --plugin " + std::string(FORMATION_TURN_RATE_PLUGIN));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::istringstream lines(ReadFile(dir / "run" / "trajectory.csv"));
  std::string line, header;
  std::getline(lines, header);
  const size_t theta_column = [&] {
    std::istringstream fields(header);
    std::string field;
    for (size_t c = 0; std::getline(fields, field, ','); ++c) {
      if (field == "theta") return c;
    }
    return std::string::npos;
  }();
  ASSERT_NE(theta_column, std::string::npos) << header;
  std::vector<double> last_theta;
  while (std::getline(lines, line)) {
    std::istringstream fields(line);
    std::string field;
    std::vector<std::string> row;
    while (std::getline(fields, field, ',')) row.push_back(field);
    if (row.size() > theta_column && row[0] == "2") last_theta.push_back(std::stod(row[theta_column]));
  }
  ASSERT_EQ(last_theta.size(), 2u);
  const double lambda = 10.0, dt = 0.001;
  const double turned = 2000 * 0.8 / lambda * (1 - std::exp(-lambda * dt));
  EXPECT_NEAR(last_theta[0], 0.1 + turned, 1e-9);
  EXPECT_NEAR(last_theta[1], -0.3 + turned, 1e-9);
}

}  // namespace
}  // namespace formation
