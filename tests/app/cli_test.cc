// The `formation` command end to end, as a user runs it.

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "test_util.h"

namespace formation {
namespace {

namespace fs = std::filesystem;

using CliResult = testing::CommandResult;
using testing::ReadFile;

CliResult RunCli(const std::string& arguments) { return testing::RunFormation(arguments); }

const std::string kPaperScene = std::string(FORMATION_SOURCE_DIR) + "/scenes/paper_square.yaml";

TEST(Cli, RunWritesTheRunDirectory) {
  const fs::path out = testing::FreshTempDirectory("cli_run");
  const CliResult result = RunCli("run " + kPaperScene + " --duration 2 --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("paper-square [ideal]: ok"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("real time"), std::string::npos);

  const std::string csv = ReadFile(out / "trajectory.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t,robot,x,y,v,theta,v_cmd,theta_cmd,x_ref,y_ref,e_x,e_y,distance,angle");
  const long rows = std::count(csv.begin(), csv.end(), '\n') - 1;
  EXPECT_EQ(rows, 4 * 201);  // t = 0, 0.01, ..., 2
  EXPECT_NE(csv.find("\n2,f3,"), std::string::npos);

  const std::string summary = ReadFile(out / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"ok\""), std::string::npos);
  EXPECT_NE(summary.find("\"steps\": 2000"), std::string::npos);
  EXPECT_NE(summary.find("\"backend\": \"ideal\""), std::string::npos);
  EXPECT_NE(ReadFile(out / "scene.yaml").find("duration: 2"), std::string::npos);
}

TEST(Cli, ResolvedSceneRepeatsTheRunExactly) {
  const fs::path first = testing::FreshTempDirectory("cli_first"),
                 second = testing::FreshTempDirectory("cli_second");
  ASSERT_EQ(RunCli("run " + kPaperScene + " --duration 1 -q --out " + first.string()).exit_code, 0);
  const CliResult again =
      RunCli("run " + (first / "scene.yaml").string() + " -q --out " + second.string());
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(ReadFile(first / "trajectory.csv"), ReadFile(second / "trajectory.csv"));
}

TEST(Cli, SetOverridesRecordThemselvesAndTheResolvedSceneRepeatsTheRun) {
  const fs::path out = testing::FreshTempDirectory("cli_set");
  const CliResult first = RunCli(
      "run " + kPaperScene +
      " --duration 1 --set controller.k=6 --set 'followers[*].start.v=0' -q --out " + out.string());
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::string scene = ReadFile(out / "scene.yaml");
  EXPECT_NE(scene.find("#   --set controller.k=6\n#   --set followers[*].start.v=0\n"),
            std::string::npos)
      << scene;
  EXPECT_NE(scene.find("k: 6,"), std::string::npos) << scene;
  const fs::path again = testing::FreshTempDirectory("cli_set_again");
  ASSERT_EQ(
      RunCli("run " + (out / "scene.yaml").string() + " -q --out " + again.string()).exit_code, 0);
  EXPECT_EQ(ReadFile(out / "trajectory.csv"), ReadFile(again / "trajectory.csv"));
}

TEST(Cli, ABadSetIsBadInputNamingItAndWritesNothing) {
  const fs::path out = testing::FreshTempDirectory("cli_bad_set");
  const CliResult result =
      RunCli("run " + kPaperScene + " --set followers[1].distance=-2 --out " + out.string());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("--set followers[1].distance=-2: followers[1].distance: = -2. "
                               "Violated constraint: distance in (0, 1e7] m"),
            std::string::npos)
      << result.output;
  EXPECT_FALSE(fs::exists(out));
  // A raw newline would break the resolved scene's comment line that lists the --set.
  const CliResult newline =
      RunCli("run " + kPaperScene + " --set \"$(printf 'name=\"a\\nb: 1\"')\" --out " +
             out.string());
  EXPECT_EQ(newline.exit_code, 1) << newline.output;
  EXPECT_NE(newline.output.find("holds a control character (byte 10 at offset 7)"),
            std::string::npos)
      << newline.output;
  EXPECT_FALSE(fs::exists(out));
  // Written as YAML's escape, the same value is one line, and the resolved scene runs again.
  const CliResult escaped = RunCli("run " + kPaperScene + " --duration 1 -q --set 'name=\"a\\nb: 1\"'"
                                   " --out " + out.string());
  ASSERT_EQ(escaped.exit_code, 0) << escaped.output;
  const CliResult again = RunCli("run " + (out / "scene.yaml").string() + " -q --out " +
                                 (out.string() + "_again"));
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(ReadFile(out / "trajectory.csv"), ReadFile(out.string() + "_again/trajectory.csv"));
  fs::remove_all(out.string() + "_again");
}

TEST(Cli, TheDelayedLinkSceneHoldsItsFormationAndReportsItsLinks) {
  const std::string scene = std::string(FORMATION_SOURCE_DIR) + "/scenes/delay.yaml";
  const fs::path out = testing::FreshTempDirectory("cli_delay");
  const fs::path again = testing::FreshTempDirectory("cli_delay_again");
  const fs::path other = testing::FreshTempDirectory("cli_delay_other_seed");
  ASSERT_EQ(RunCli("run " + scene + " -q --out " + out.string()).exit_code, 0);
  ASSERT_EQ(RunCli("run " + scene + " -q --out " + again.string()).exit_code, 0);
  ASSERT_EQ(
      RunCli("run " + scene + " -q --set communication.seed=2 --out " + other.string()).exit_code,
      0);
  const std::string summary = ReadFile(out / "summary.json");
  // 3001 messages per link, 10 % lost after the first: 300 ± 4σ (σ ≈ 16).
  for (const char* link : {"\"to\": \"f1\"", "\"to\": \"f2\"", "\"to\": \"f3\""}) {
    const size_t at = summary.find(link);
    ASSERT_NE(at, std::string::npos) << summary;
    EXPECT_NE(summary.find("\"sent\": 3001", at), std::string::npos);
    const size_t lost_at = summary.find("\"lost\": ", at);
    const long lost = std::stol(summary.substr(lost_at + 8));
    EXPECT_NEAR(static_cast<double>(lost), 300.0, 4 * 16.4) << link;
  }
  // Steering for where the leader was ~0.1 s ago at ~0.5 m/s, each follower ends some
  // centimetres behind its true slot: more than over the ideal link, less than 10 cm.
  const fs::path ideal = testing::FreshTempDirectory("cli_delay_ideal_link");
  ASSERT_EQ(
      RunCli("run " + scene + " -q --set 'communication={}' --out " + ideal.string()).exit_code, 0);
  const std::string ideal_summary = ReadFile(ideal / "summary.json");
  const auto final_error = [](const std::string& text, const std::string& robot) {
    const size_t at = text.find("{\"name\": \"" + robot + "\"");
    return std::stod(text.substr(text.find("\"final_error\": ", at) + 15));
  };
  for (const char* robot : {"f1", "f2", "f3"}) {
    EXPECT_LT(final_error(summary, robot), 0.1) << robot;
    EXPECT_GT(final_error(summary, robot), 4 * final_error(ideal_summary, robot)) << robot;
    EXPECT_LT(final_error(ideal_summary, robot), 0.01) << robot;
  }
  EXPECT_EQ(ReadFile(out / "trajectory.csv"), ReadFile(again / "trajectory.csv"));
  EXPECT_NE(ReadFile(out / "trajectory.csv"), ReadFile(other / "trajectory.csv"));
  EXPECT_NE(ReadFile(out / "scene.yaml")
                .find("communication: {period: 0.02, delay: 0.05, "
                      "loss: 0.1, seed: 1}"),
            std::string::npos);
}

TEST(Cli, TheReshapeSceneOpensItsSquareIntoAWedgeOnBothBackends) {
  const std::string scene = std::string(FORMATION_SOURCE_DIR) + "/scenes/reshape.yaml";
  const fs::path out = testing::FreshTempDirectory("cli_reshape");
  const CliResult result = RunCli("compare " + scene + " -q --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  // The wedge at the end: (d, φ) = (√2, π/3), (√2, −π/3), (2√2, π/3).
  const std::map<std::string, std::pair<double, double>> wedge = {
      {"f1", {std::sqrt(2.0), M_PI / 3}},
      {"f2", {std::sqrt(2.0), -M_PI / 3}},
      {"f3", {2 * std::sqrt(2.0), M_PI / 3}}};
  for (const char* backend : {"ideal", "bullet"}) {
    const testing::CsvTable table = testing::ReadCsv(out / backend / "trajectory.csv");
    // While the slots move (t from 16 s to 35 s) every follower stays within the tanh boundary
    // layer of the fixed square's disturbances, as in paper_square_limited (2.5 cm). The
    // window opens 1 s late: under Bullet the square's robots bump before it (the leader with
    // f1 and f2 between 9 and 12 s), and the robot following a bumped one can still be
    // catching up when the slots start moving (f3 0.17 m off at 16.0 s, 1.5 cm at 16.5 s,
    // once the casters became constraint rows).
    double worst = 0.0;
    std::map<std::string, std::vector<std::string>> last;
    for (const std::vector<std::string>& row : table.rows) {
      if (row[1] == "leader") continue;
      const double t = std::stod(row[0]);
      if (t >= 17.0 && t <= 35.0) {
        worst = std::max(worst, std::hypot(std::stod(row[table.Column("e_x")]),
                                           std::stod(row[table.Column("e_y")])));
      }
      last[row[1]] = row;
    }
    EXPECT_LT(worst, 0.03) << backend;
    for (const auto& [name, slot] : wedge) {
      EXPECT_NEAR(std::stod(last[name][table.Column("distance")]), slot.first, 0.01)
          << backend << " " << name;
      EXPECT_NEAR(std::stod(last[name][table.Column("angle")]), slot.second, 0.01)
          << backend << " " << name;
    }
    // summary.json gives the desired shape as the expressions.
    EXPECT_NE(ReadFile(out / backend / "summary.json")
                  .find("\"distance\": \"2 + 0.8284271247*0.5*(1 + tanh(0.5*(t - 25)))\""),
              std::string::npos);
  }
  EXPECT_EQ(ReadFile(out / "comparison.json").find("mirrored"), std::string::npos);
}

TEST(Cli, TheObstacleSceneStopsARobotAtTheWallAndTheIdealModelReportsTheOverlap) {
  const std::string scene = std::string(FORMATION_SOURCE_DIR) + "/scenes/obstacles.yaml";
  const fs::path out = testing::FreshTempDirectory("cli_obstacles");
  const CliResult result = RunCli("compare " + scene + " -q --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  // Under bullet f1's axle midpoint never passes the wall's near face (x = 5.9 m): it drives
  // up to it and stays there, stopped, while the others go on.
  const testing::CsvTable bullet = testing::ReadCsv(out / "bullet" / "trajectory.csv");
  double furthest = -1e9, last_x = 0.0, last_v = 1.0, leader_x = 0.0;
  for (const std::vector<std::string>& row : bullet.rows) {
    if (row[1] == "leader") leader_x = std::stod(row[bullet.Column("x")]);
    if (row[1] != "f1") continue;
    last_x = std::stod(row[bullet.Column("x")]);
    last_v = std::stod(row[bullet.Column("v")]);
    furthest = std::max(furthest, last_x);
  }
  EXPECT_LT(furthest, 5.9);
  EXPECT_GT(last_x, 5.5);
  EXPECT_LT(std::abs(last_v), 0.01);
  EXPECT_GT(leader_x, 14.5);
  // Its contacts are counted as obstacle collisions, apart from robot-robot ones; nobody
  // touches the pillar.
  const std::string bullet_summary = ReadFile(out / "bullet" / "summary.json");
  EXPECT_NE(bullet_summary.find("\"obstacle_collisions\": {\"count\": 1, \"events\": [{\"t\": "),
            std::string::npos)
      << bullet_summary;
  EXPECT_NE(bullet_summary.find("\"robot\": \"f1\", \"obstacle\": \"world.obstacles[0]\"}]}"),
            std::string::npos);
  EXPECT_NE(bullet_summary.find("\"collisions\": {\"count\": 0,"), std::string::npos);
  // The ideal model drives f1 through the wall: its footprint of radius r overlaps the 0.2 m
  // thick wall over 0.2 + 2r metres at 0.5 m/s, sampled every 1 ms.
  const std::string ideal_summary = ReadFile(out / "ideal" / "summary.json");
  const std::string f1_entry = "{\"name\": \"f1\", \"footprint_radius\": ";
  const size_t at = ideal_summary.find(f1_entry);
  ASSERT_NE(at, std::string::npos) << ideal_summary;
  const double radius = std::stod(ideal_summary.substr(at + f1_entry.size()));
  const double time = std::stod(ideal_summary.substr(ideal_summary.find("\"time\": ", at) + 8));
  EXPECT_NEAR(time, (0.2 + 2 * radius) / 0.5, 0.002);
  for (const char* other : {"leader", "f2", "f3"}) {
    const size_t other_at =
        ideal_summary.find(std::string("{\"name\": \"") + other + "\", \"footprint_radius\": ");
    ASSERT_NE(other_at, std::string::npos) << other;
    EXPECT_EQ(ideal_summary.find("\"time\": 0,", other_at),
              ideal_summary.find("\"time\": ", other_at))
        << other;
  }
  EXPECT_NE(ideal_summary.find("robot f1: its footprint overlapped an obstacle"),
            std::string::npos);
  // The comparison says both.
  const std::string comparison = ReadFile(out / "comparison.json");
  EXPECT_NE(comparison.find("f1 drives through obstacles for"), std::string::npos) << comparison;
  EXPECT_NE(comparison.find("hits obstacles 1 time under bullet"), std::string::npos);
}

TEST(Cli, PerceivedCsvLogsTheMessageAgesAndMeasurementsTheControllersUsed) {
  // A periodic, delayed link without loss: sent every 20 steps, usable 50 steps later, so from
  // t = 0.05 s on each follower uses a message 0.05 s to 0.069 s old. Exact sensors: the
  // measurements are the true states of trajectory.csv.
  const std::string scene = std::string(FORMATION_SOURCE_DIR) + "/scenes/delay.yaml";
  const fs::path out = testing::FreshTempDirectory("cli_perceived");
  ASSERT_EQ(
      RunCli("run " + scene +
             " -q --duration 5 --log-every 0.001 --set communication.loss=0 --out " + out.string())
          .exit_code,
      0);
  const testing::CsvTable perceived = testing::ReadCsv(out / "perceived.csv");
  const testing::CsvTable truth = testing::ReadCsv(out / "trajectory.csv");
  ASSERT_EQ(perceived.header,
            (std::vector<std::string>{"t", "robot", "x", "y", "v", "theta", "heading_rate", "x_ref",
                                      "y_ref", "message_age"}));
  ASSERT_EQ(perceived.rows.size(), truth.rows.size());
  ASSERT_EQ(perceived.rows.size(), 4u * 5001u);
  double min_age = 1.0, max_age = 0.0;
  long steered_elsewhere = 0;
  for (size_t r = 0; r < perceived.rows.size(); ++r) {
    const std::vector<std::string>& row = perceived.rows[r];
    ASSERT_EQ(row[1], truth.rows[r][1]);
    for (const char* column : {"t", "x", "y", "v", "theta"}) {
      ASSERT_EQ(row[perceived.Column(column)], truth.rows[r][truth.Column(column)]) << column;
    }
    if (row[1] == "leader") {
      EXPECT_EQ(row[9], "");
      EXPECT_EQ(row[7], truth.rows[r][truth.Column("x_ref")]);
      continue;
    }
    const double t = std::stod(row[0]), age = std::stod(row[9]);
    EXPECT_LE(age, t + 1e-12);
    if (t < 0.05 - 1e-9) continue;
    min_age = std::min(min_age, age), max_age = std::max(max_age, age);
    steered_elsewhere += row[7] != truth.rows[r][truth.Column("x_ref")];
  }
  EXPECT_NEAR(min_age, 0.05, 1e-12);
  EXPECT_NEAR(max_age, 0.069, 1e-12);
  // The slot steered for is the one from the old message, not the true one logged in
  // trajectory.csv.
  EXPECT_GT(steered_elsewhere, 3 * 4900);
  // A run with ideal sensing and links writes none, and removes one an earlier run left.
  ASSERT_EQ(RunCli("run " + scene + " -q --force --duration 1 --set 'communication={}' --out " +
                   out.string())
                .exit_code,
            0);
  EXPECT_FALSE(fs::exists(out / "perceived.csv"));
}

TEST(Cli, TheNoisySceneRepeatsFromItsSeedAndShowsWhereNoiseHurts) {
  const std::string scene = std::string(FORMATION_SOURCE_DIR) + "/scenes/noisy.yaml";
  const auto run = [&](const std::string& name, const std::string& options) {
    const fs::path out = testing::FreshTempDirectory("cli_noisy_" + name);
    const CliResult result = RunCli("run " + scene + " -q " + options + " --out " + out.string());
    EXPECT_EQ(result.exit_code, 0) << result.output;
    return out;
  };
  const auto max_follower_error = [](const fs::path& out) {
    const std::string summary = ReadFile(out / "summary.json");
    double worst = 0.0;
    for (const char* robot : {"f1", "f2", "f3"}) {
      const size_t at = summary.find(std::string("{\"name\": \"") + robot + "\"");
      worst =
          std::max(worst, std::stod(summary.substr(summary.find("\"final_error\": ", at) + 15)));
    }
    return worst;
  };
  // The followers' median distance from their slots after 20 s, from trajectory.csv.
  const auto median_follower_error = [](const fs::path& out) {
    const testing::CsvTable table = testing::ReadCsv(out / "trajectory.csv");
    std::vector<double> errors;
    for (const std::vector<std::string>& row : table.rows) {
      if (row[1] == "leader" || std::stod(row[0]) < 20.0) continue;
      errors.push_back(
          std::hypot(std::stod(row[table.Column("e_x")]), std::stod(row[table.Column("e_y")])));
    }
    if (errors.empty()) return std::nan("");
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    return errors[errors.size() / 2];
  };
  const fs::path first = run("first", ""), again = run("again", ""),
                 other = run("other", "--set sensing.seed=2");
  EXPECT_EQ(ReadFile(first / "trajectory.csv"), ReadFile(again / "trajectory.csv"));
  EXPECT_EQ(ReadFile(first / "perceived.csv"), ReadFile(again / "perceived.csv"));
  EXPECT_NE(ReadFile(first / "trajectory.csv"), ReadFile(other / "trajectory.csv"));
  EXPECT_GT(median_follower_error(first), 0.5) << "the ideal model's formation breaks up";
  EXPECT_LT(max_follower_error(run("followers_only",
                                   "--set 'sensing={}' --set "
                                   "'followers[*].sensing={position: 0.01, "
                                   "heading: 0.005, speed: 0.02, "
                                   "heading_rate: 0.01}'")),
            0.01);
  // Under physics the followers are mostly near their slots (about 5 cm), with excursions
  // (docs/controller.md).
  EXPECT_LT(median_follower_error(run("bullet", "--backend bullet --duration 40")), 0.1);
  // perceived.csv holds the measurements: the true positions plus noise of the scene's 1 cm
  // (σ of 4 × 1201 × 2 samples: within 5 %), and no message older than the control period.
  const testing::CsvTable perceived = testing::ReadCsv(first / "perceived.csv");
  const testing::CsvTable truth = testing::ReadCsv(first / "trajectory.csv");
  ASSERT_EQ(perceived.rows.size(), truth.rows.size());
  double sum = 0.0, sum_squares = 0.0;
  long samples = 0;
  for (size_t r = 0; r < perceived.rows.size(); ++r) {
    for (const char* column : {"x", "y"}) {
      const double noise = std::stod(perceived.rows[r][perceived.Column(column)]) -
                           std::stod(truth.rows[r][truth.Column(column)]);
      sum += noise, sum_squares += noise * noise, ++samples;
    }
    if (perceived.rows[r][1] != "leader") {
      EXPECT_EQ(perceived.rows[r][9], "0");
    }
  }
  const double mean = sum / static_cast<double>(samples);
  EXPECT_NEAR(mean, 0.0, 4 * 0.01 / std::sqrt(static_cast<double>(samples)));
  EXPECT_NEAR(std::sqrt(sum_squares / static_cast<double>(samples) - mean * mean), 0.01, 5e-4);
}

TEST(Cli, ExistingRunIsNotOverwrittenWithoutForce) {
  const fs::path out = testing::FreshTempDirectory("cli_force");
  ASSERT_EQ(RunCli("run " + kPaperScene + " --duration 0.5 -q --out " + out.string()).exit_code, 0);
  const CliResult refused = RunCli("run " + kPaperScene + " --duration 0.5 --out " + out.string());
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.output.find("--force"), std::string::npos);
  EXPECT_EQ(
      RunCli("run " + kPaperScene + " --duration 0.5 -q --force --out " + out.string()).exit_code,
      0);
}

TEST(Cli, BadSceneFailsWithFileLineAndKeyAndWritesNothing) {
  const fs::path dir = testing::FreshTempDirectory("cli_bad");
  fs::create_directories(dir);
  std::string scene = ReadFile(kPaperScene);
  scene.replace(scene.find("distance: 2.0"), 13, "distance: -2.0");
  std::ofstream(dir / "bad.yaml") << scene;
  const CliResult result =
      RunCli("run " + (dir / "bad.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("bad.yaml:29:15:"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("followers[2].distance"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  const CliResult validate = RunCli("validate " + (dir / "bad.yaml").string());
  EXPECT_EQ(validate.exit_code, 1);
  EXPECT_NE(validate.output.find("Violated constraint: distance in (0, 1e7] m"), std::string::npos);
}

TEST(Cli, BadOptionValueIsRefused) {
  const CliResult result = RunCli("run " + kPaperScene + " --dt -1 --out /tmp/never");
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("dt > 0"), std::string::npos) << result.output;
  EXPECT_EQ(RunCli("run " + kPaperScene + " --backend warp").exit_code, 1);
}

TEST(Cli, ValidateDescribesTheFormation) {
  const CliResult result = RunCli("validate " + kPaperScene);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("is valid: 4 robots"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("f3 (follows leader, d = 2 m"), std::string::npos);
}

TEST(Cli, UnstableRunExitsNonZeroAndKeepsItsLog) {
  const fs::path dir = testing::FreshTempDirectory("cli_unstable");
  fs::create_directories(dir);
  std::string scene = ReadFile(kPaperScene);
  scene.replace(scene.find("k: 4.0"), 6, "k: 1e6");
  std::ofstream(dir / "huge_gain.yaml") << scene;
  const CliResult result = RunCli("run " + (dir / "huge_gain.yaml").string() +
                                  " --dt 0.05 --log-every 0.05 --out " + (dir / "out").string());
  EXPECT_EQ(result.exit_code, 3) << result.output;
  const std::string summary = ReadFile(dir / "out" / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"unstable\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("robot "), std::string::npos) << summary;
  EXPECT_NE(ReadFile(dir / "out" / "trajectory.csv").find("\n0,f3,"), std::string::npos);
}

TEST(Cli, HelpListsTheSubcommands) {
  const CliResult result = RunCli("--help");
  EXPECT_EQ(result.exit_code, 0);
  for (const char* word : {"run", "validate", "plot", "Exit codes"}) {
    EXPECT_NE(result.output.find(word), std::string::npos) << word;
  }
  EXPECT_NE(RunCli("run --help").output.find("--duration"), std::string::npos);
}

TEST(Cli, PlotWritesTheFigures) {
  if (testing::SkipWithoutPython()) GTEST_SKIP() << "no /usr/bin/python3";
  const fs::path out = testing::FreshTempDirectory("cli_plot");
  ASSERT_EQ(RunCli("run " + kPaperScene + " --duration 3 -q --out " + out.string()).exit_code, 0);
  const CliResult result = RunCli("plot " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  for (const char* name : {"trajectories.png", "formation_distances.png", "formation_angles.png",
                           "speed_commands.png", "heading_commands.png", "tracking_errors.png"}) {
    EXPECT_GT(fs::file_size(out / name), 10000u) << name;
  }
}

// plot and report take a comparison of any backends: the directory's comparison.json names
// them (they looked for ideal/ and bullet/, and refused ideal + ode as "not a comparison").
TEST(Cli, PlotAndReportTakeAComparisonOfAnyBackends) {
  if (testing::SkipWithoutPython()) GTEST_SKIP() << "no /usr/bin/python3";
  const fs::path out = testing::FreshTempDirectory("cli_plot_ideal_ode");
  ASSERT_EQ(RunCli("compare " + std::string(FORMATION_SOURCE_DIR) +
                   "/scenes/paper_square_limited.yaml --backends ideal,ode --duration 2 -q --out " +
                   out.string())
                .exit_code,
            0);
  const CliResult plot = RunCli("plot " + out.string());
  ASSERT_EQ(plot.exit_code, 0) << plot.output;
  EXPECT_GT(fs::file_size(out / "deviation.png"), 10000u);
  const CliResult report = RunCli("report " + out.string());
  ASSERT_EQ(report.exit_code, 0) << report.output;
  const std::string html = ReadFile(out / "report.html");
  EXPECT_NE(html.find("ode against ideal"), std::string::npos) << html.substr(0, 2000);
  // Which backend is a model and which an engine comes from the runs (summary.json's
  // physics_engine, from the registry), not from the names.
  EXPECT_NE(ReadFile(out / "ideal" / "summary.json").find("\"physics_engine\": false"),
            std::string::npos);
  EXPECT_NE(ReadFile(out / "ode" / "summary.json").find("\"physics_engine\": true"),
            std::string::npos);
  ASSERT_EQ(ReadFile(out / "comparison.json").find("\"differences\": []"), std::string::npos)
      << "the limited scene's first 2 s depart on ode";
  EXPECT_NE(html.find("Where physics departs from the ideal model"), std::string::npos);
  const fs::path engines = testing::FreshTempDirectory("cli_report_bullet_ode");
  ASSERT_EQ(RunCli("compare " + std::string(FORMATION_SOURCE_DIR) +
                   "/scenes/paper_square_limited.yaml --backends bullet,ode --duration 2 -q "
                   "--report --out " +
                   engines.string())
                .exit_code,
            0);
  const std::string between = ReadFile(engines / "report.html");
  EXPECT_EQ(between.find("Where physics departs"), std::string::npos);
  if (ReadFile(engines / "comparison.json").find("\"differences\": []") == std::string::npos) {
    EXPECT_NE(between.find("Where ode departs from bullet"), std::string::npos);
  }
}

}  // namespace
}  // namespace formation

namespace formation {
namespace {

// Runs `scene` on the ideal backend into `run_dir`, then tests/reference/ideal_reference.py on
// it at 1e-9 m: the reference's exit status (−1 when the run itself failed) and what was
// printed.
std::pair<int, std::string> RunAgainstReference(const std::string& scene, const fs::path& run_dir,
                                                const std::string& options = "") {
  const CliResult run = RunCli("run " + scene + " " + options + " -q --out " + run_dir.string());
  if (run.exit_code != 0) return {-1, run.output};
  const std::string command = "/usr/bin/python3 " + std::string(FORMATION_SOURCE_DIR) +
                              "/tests/reference/ideal_reference.py " + run_dir.string() +
                              " 1e-9 2>&1";
  std::FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[1024];
  while (size_t n = std::fread(buffer, 1, sizeof(buffer), pipe)) output.append(buffer, n);
  return {pclose(pipe), output};
}

// tests/reference/ideal_reference.py re-implements NOTES.md and the discrete scheme in plain
// Python (libm's sin, cos, tanh); every shipped scene must agree with it at every sample.
TEST(Cli, ShippedScenesMatchAnIndependentImplementation) {
  if (testing::SkipWithoutPython()) GTEST_SKIP() << "no /usr/bin/python3";
  // wedge_6 uses muParser's ?: which the Python reference does not parse.
  for (const char* scene :
       {"paper_square", "paper_square_limited", "chain", "circle", "line_abreast"}) {
    const auto [status, output] =
        RunAgainstReference(std::string(FORMATION_SOURCE_DIR) + "/scenes/" + scene + ".yaml",
                            testing::FreshTempDirectory(std::string("cli_reference_") + scene));
    EXPECT_EQ(status, 0) << scene << ":\n" << output;
  }
}

// Delayed, periodic links (no losses: the reference draws none) against the reference's own
// reading of the definition: the newest message sent at a multiple of the period at least
// `delay` before, the one sent at t = 0 before that.
TEST(Cli, DelayedPeriodicLinksMatchAnIndependentImplementation) {
  if (testing::SkipWithoutPython()) GTEST_SKIP() << "no /usr/bin/python3";
  const std::string scene = std::string(FORMATION_SOURCE_DIR) + "/scenes/delay.yaml";
  for (const char* link : {"communication.loss=0", "communication={period: 0.005, delay: 0.0125}",
                           "communication={delay: 0.3}"}) {
    const auto [status, output] =
        RunAgainstReference(scene, testing::FreshTempDirectory("cli_reference_delay"),
                            std::string("--duration 20 --set '") + link + "'");
    EXPECT_EQ(status, 0) << link << ":\n" << output;
  }
  // The reference refuses what it does not model, so that a pass means something.
  const auto [lossy, output] = RunAgainstReference(
      scene, testing::FreshTempDirectory("cli_reference_lossy"), "--duration 1");
  EXPECT_NE(lossy, 0) << output;
}

// Formations that change shape, alone and over a delayed, periodic link, and a chain whose
// second-level follower's slot moves while the robot it follows changes its own slot.
TEST(Cli, ChangingShapesMatchAnIndependentImplementation) {
  if (testing::SkipWithoutPython()) GTEST_SKIP() << "no /usr/bin/python3";
  const std::string scene = std::string(FORMATION_SOURCE_DIR) + "/scenes/reshape.yaml";
  for (const char* options :
       {"", "--set 'communication={period: 0.02, delay: 0.05}'",
        "--set 'followers[2].follows=f1' --set 'followers[2].angle=\"0.3*sin(t/2)\"'"}) {
    const auto [status, output] =
        RunAgainstReference(scene, testing::FreshTempDirectory("cli_reference_reshape"),
                            std::string("--duration 40 ") + options);
    EXPECT_EQ(status, 0) << options << ":\n" << output;
  }
}

// lpsi (Desai et al.'s l-ψ control, issue 34's equations) against the reference's own
// implementation of those equations: a straight path and curves, chains, moving slots, delayed
// and periodic links, limits, and mixed with the other laws (the leader runs sliding_mode).
TEST(Cli, LpsiMatchesItsEquationsInAnIndependentImplementation) {
  if (testing::SkipWithoutPython()) GTEST_SKIP() << "no /usr/bin/python3";
  const fs::path dir = testing::FreshTempDirectory("cli_reference_lpsi");
  fs::create_directories(dir);
  const fs::path straight = dir / "straight.yaml";
  std::ofstream(straight) << "name: straight\ntime: {duration: 30, dt: 0.001, log_every: 0.01}\n"
                             "leader: {name: l, start: {x: 0, y: 0, v: 0, theta: 0},"
                             " path: {x: \"0.5*t\", y: \"0\"}}\nfollowers:\n"
                             "  - {name: a, distance: 1, angle: 0.5, start: {x: -1.5, y: 0.3, v: 0,"
                             " theta: 0.4}}\n"
                             "  - {name: b, follows: a, distance: 1, angle: 0, start: {x: -2, y: "
                             "0.5, v: 0, theta: 0}}\n";
  const std::string scenes = std::string(FORMATION_SOURCE_DIR) + "/scenes/";
  const std::string lpsi = "--set 'followers[*].controller.law=lpsi' ";
  const std::pair<std::string, std::string> cases[] = {
      {straight.string(), ""},
      {scenes + "circle.yaml", ""},
      {scenes + "chain.yaml", ""},
      {scenes + "reshape.yaml", "--duration 40"},
      {scenes + "reshape.yaml", "--duration 40 --set 'communication={period: 0.02, delay: 0.05}'"},
      {scenes + "delay.yaml", "--duration 20 --set 'communication={period: 0.005, delay: 0.0125}'"},
      {scenes + "chain.yaml",
       "--set controller.v_max=0.6 --set controller.omega_max=1.5 --set controller.direction=forward"},
      {scenes + "paper_square.yaml", "--set 'followers[0].controller.law=kanayama'"},
  };
  for (const auto& [scene, options] : cases) {
    const auto [status, output] =
        RunAgainstReference(scene, dir / "run", lpsi + options + " --force");
    EXPECT_EQ(status, 0) << scene << " " << options << ":\n" << output;
  }
  // On the straight path without disturbances every follower, the chain's included, converges
  // exactly.
  const CliResult run = RunCli("run " + straight.string() + " " + lpsi + "-q --force --out " +
                               (dir / "straight").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string summary = testing::ReadFile(dir / "straight" / "summary.json");
  int robots = 0;
  const std::string key = "\"final_error\": ";
  for (size_t at = summary.find(key); at != std::string::npos; at = summary.find(key, at + 1)) {
    EXPECT_LT(std::stod(summary.substr(at + key.size())), 1e-9) << summary;
    ++robots;
  }
  EXPECT_EQ(robots, 3) << summary;
}

// The same for the low-speed variants, on scenes written for them: robots from rest, and
// followers whose slots start behind them.
TEST(Cli, LowSpeedVariantsMatchAnIndependentImplementation) {
  if (testing::SkipWithoutPython()) GTEST_SKIP() << "no /usr/bin/python3";
  for (const std::string controller :
       {"low_speed: hysteresis", "direction: forward", "low_speed: hysteresis, v_min: 0.5",
        "low_speed: paper, direction: forward, v_min: 0.3"}) {
    const fs::path dir = testing::FreshTempDirectory("cli_reference_low_speed");
    fs::create_directories(dir);
    const fs::path scene = dir / "scene_in.yaml", out = dir / "run";
    std::ofstream(scene) << "name: low-speed\ntime: {duration: 20, dt: 0.001, log_every: 0.01}\n"
                            "controller: {v_max: 3, omega_max: 20, " +
                                controller +
                                "}\ndisturbance: {v: \"0.3*sin(t)\", theta: \"0.3*cos(t)\"}\n"
                                "leader: {name: l, start: {x: 1, y: 1, v: 0, theta: 2.5},"
                                " path: {x: \"t/2\", y: \"sin(t/4)\"}}\nfollowers:\n"
                                "  - {name: a, distance: 1, angle: 0.5, start: {x: 2, y: 0, v: "
                                "0, theta: -1}}\n"
                                "  - {name: b, follows: a, distance: 1.2, angle: -0.4, start: "
                                "{x: -1, y: 1, v: -0.2, theta: 3}}\n";
    const auto [status, output] = RunAgainstReference(scene.string(), out);
    EXPECT_EQ(status, 0) << controller << ":\n" << output;
  }
}

}  // namespace
}  // namespace formation

namespace formation {
namespace {

TEST(Cli, BulletRunWritesTheTrackerLog) {
  const fs::path out = testing::FreshTempDirectory("cli_bullet");
  const CliResult result = RunCli("run " + std::string(FORMATION_SOURCE_DIR) +
                                  "/scenes/paper_square_limited.yaml --backend bullet "
                                  "--duration 1 --out " +
                                  out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::string tracker = ReadFile(out / "tracker.csv");
  EXPECT_EQ(tracker.substr(0, tracker.find('\n')),
            "t,robot,v_cmd,theta_cmd,v_model,theta_model,v,theta,wheel_left_target,"
            "wheel_right_target,wheel_left,wheel_right,v_lag,theta_lag,clamped");
  EXPECT_EQ(std::count(tracker.begin(), tracker.end(), '\n') - 1, 4 * 101);
  const std::string summary = ReadFile(out / "summary.json");
  EXPECT_NE(summary.find("\"backend\": \"bullet\""), std::string::npos);
  EXPECT_NE(summary.find("\"physics_rate\": 1000"), std::string::npos);
  EXPECT_NE(summary.find("\"collisions\""), std::string::npos);
}

TEST(Cli, TrackerLogsTheUnclampedLagModelOfTheLoggedCommands) {
  // Logged every control step at 1000 Hz physics (one physics step per control step), the
  // lag columns must be eq. (1) integrated exactly from the start under the logged commands
  // and the scene's disturbance sin(t), taken at the middle of each step as the plant does.
  const fs::path out = testing::FreshTempDirectory("cli_tracker_lag");
  const CliResult result = RunCli("run " + std::string(FORMATION_SOURCE_DIR) +
                                  "/scenes/paper_square_limited.yaml --backend bullet "
                                  "--duration 2 --log-every 0.001 --out " +
                                  out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  std::istringstream rows(ReadFile(out / "tracker.csv"));
  std::string row;
  std::getline(rows, row);
  double v = 0.5, theta = 0.7853981634;  // the leader's start
  double v_cmd = 0.0, theta_cmd = 0.0, t_previous = 0.0;
  long checked = 0, clamped = 0;
  double worst = 0.0;
  while (std::getline(rows, row)) {
    std::vector<std::string> cells;
    std::stringstream fields(row);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 15u) << row;
    if (cells[1] != "leader") continue;
    const double t = std::stod(cells[0]);
    if (t > 0.0) {
      const double h = t - t_previous, w = std::sin(t_previous + 0.5 * h);
      const double decay = std::exp(-10.0 * h);
      v = v_cmd + w / 10.0 + (v - v_cmd - w / 10.0) * decay;
      theta = theta_cmd + w / 10.0 + (theta - theta_cmd - w / 10.0) * decay;
    }
    const double lag_error =
        std::max(std::abs(std::stod(cells[12]) - v), std::abs(std::stod(cells[13]) - theta));
    ASSERT_FALSE(std::isnan(lag_error)) << row;
    worst = std::max(worst, lag_error);
    clamped += cells[14] == "1";
    ASSERT_TRUE(cells[14] == "0" || cells[14] == "1") << row;
    v_cmd = std::stod(cells[2]), theta_cmd = std::stod(cells[3]), t_previous = t;
    ++checked;
  }
  EXPECT_EQ(checked, 2001);
  EXPECT_LT(worst, 1e-9);
  // The violent start of this scene is out of the body's reach for a while.
  EXPECT_GT(clamped, 0);
}

TEST(Cli, CompareWritesBothRunsAndTheirDeviation) {
  const fs::path out = testing::FreshTempDirectory("cli_compare");
  const CliResult result =
      RunCli("compare " + std::string(FORMATION_SOURCE_DIR) +
             "/scenes/paper_square_limited.yaml --duration 1 --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("max dpos"), std::string::npos) << result.output;
  for (const char* file : {"ideal/trajectory.csv", "bullet/trajectory.csv", "bullet/tracker.csv",
                           "comparison.csv", "comparison.json"}) {
    EXPECT_TRUE(fs::exists(out / file)) << file;
  }
  const std::string csv = ReadFile(out / "comparison.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,robot,dx,dy,dpos,dtheta");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n') - 1, 4 * 101);
  EXPECT_NE(ReadFile(out / "comparison.json").find("\"max_position_deviation\""),
            std::string::npos);
}

TEST(Cli, BadRobotModelIsReportedBeforeAnythingRuns) {
  const fs::path dir = testing::FreshTempDirectory("cli_bad_model");
  fs::create_directories(dir);
  std::ofstream(dir / "model.yaml") << "name: broken\nchassis: {mass: 0}\n";
  std::string scene = ReadFile(kPaperScene);
  scene.replace(scene.find("name: paper-square"), 18, "name: paper-square\nmodel: model.yaml");
  std::ofstream(dir / "scene.yaml") << scene;
  const CliResult result = RunCli("run " + (dir / "scene.yaml").string() +
                                  " --backend bullet --out " + (dir / "out").string());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("model.yaml"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace formation

namespace formation {
namespace {

// Width and height from a PNG's IHDR chunk.
std::pair<int, int> PngSize(const fs::path& path) {
  const std::string bytes = ReadFile(path);
  const auto word = [&](size_t at) {
    return (static_cast<unsigned char>(bytes[at]) << 24) |
           (static_cast<unsigned char>(bytes[at + 1]) << 16) |
           (static_cast<unsigned char>(bytes[at + 2]) << 8) |
           static_cast<unsigned char>(bytes[at + 3]);
  };
  return {static_cast<int>(word(16)), static_cast<int>(word(20))};
}

TEST(Cli, FramesOfAShortRunHaveTheExpectedCountSizeAndNames) {
  const fs::path out = testing::FreshTempDirectory("cli_frames");
  const CliResult result =
      RunCli("run " + kPaperScene + " --duration 1 --out " + out.string() + " --frames " +
             (out / "frames").string() + " --fps 10 --size 200x120 --camera chase");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("wrote 11 frames"), std::string::npos) << result.output;
  int count = 0;
  for (const auto& entry : fs::directory_iterator(out / "frames")) {
    // timing.json, and the lock every writer of a directory holds.
    if (entry.path().filename() == "timing.json" || entry.path().filename() == ".formation") {
      continue;
    }
    ++count;
    EXPECT_EQ(entry.path().extension(), ".png") << entry.path();
  }
  EXPECT_EQ(count, 11);  // t = 0, 0.1, ..., 1
  EXPECT_NE(ReadFile(out / "frames" / "timing.json").find("\"frames\": 11,"), std::string::npos);
  ASSERT_TRUE(fs::exists(out / "frames" / "frame_00000.png"));
  ASSERT_TRUE(fs::exists(out / "frames" / "frame_00010.png"));
  EXPECT_EQ(PngSize(out / "frames" / "frame_00010.png"), std::make_pair(200, 120));
}

TEST(Cli, RenderFromTheRunDirectoryGivesTheSameFramesAsDuringTheRun) {
  const fs::path out = testing::FreshTempDirectory("cli_render_again");
  ASSERT_EQ(RunCli("run " + kPaperScene + " --duration 1 -q --out " + out.string() + " --frames " +
                   (out / "live").string() + " --fps 5 --size 160x96")
                .exit_code,
            0);
  const CliResult again = RunCli("render " + out.string() + " -q --out " +
                                 (out / "after").string() + " --fps 5 --size 160x96");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  for (int frame = 0; frame <= 5; ++frame) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%05d.png", frame);
    EXPECT_EQ(ReadFile(out / "live" / name), ReadFile(out / "after" / name)) << name;
  }
}

// The cameras move on their own clock of the samples, so a frame at time t is the same
// whether it is one of 30 frames a second or of a strip of five (as `formation report` makes).
TEST(Cli, AFrameDoesNotDependOnTheFrameRate) {
  const fs::path out = testing::FreshTempDirectory("cli_render_rate");
  ASSERT_EQ(RunCli("run " + kPaperScene + " --duration 4 -q --out " + out.string()).exit_code, 0);
  for (const char* camera : {"top", "chase"}) {
    const std::string options = std::string(" -q --size 160x96 --camera ") + camera + " --out ";
    ASSERT_EQ(RunCli("render " + out.string() + options + (out / "fast").string() + " --fps 30")
                  .exit_code,
              0);
    ASSERT_EQ(RunCli("render " + out.string() + options + (out / "slow").string() + " --fps 0.5")
                  .exit_code,
              0);
    // t = 2 s and 4 s: frames 60 and 120 at 30 fps, 1 and 2 at 0.5 fps.
    EXPECT_EQ(ReadFile(out / "fast" / "frame_00060.png"),
              ReadFile(out / "slow" / "frame_00001.png"))
        << camera;
    EXPECT_EQ(ReadFile(out / "fast" / "frame_00120.png"),
              ReadFile(out / "slow" / "frame_00002.png"))
        << camera;
    EXPECT_NE(ReadFile(out / "slow" / "frame_00001.png"),
              ReadFile(out / "slow" / "frame_00002.png"));
  }
}

// As on a Mesa of 25.1 or later: OSMesa cannot be loaded (FORMATION_OSMESA_LIBRARY names a
// library that does not exist), so auto renders with EGL, and says so.
TEST(Cli, RenderWithoutOsMesaFallsBackToEglWithTheSameFrames) {
  const fs::path out = testing::FreshTempDirectory("cli_render_egl");
  ASSERT_EQ(RunCli("run " + kPaperScene + " --duration 1 -q --out " + out.string()).exit_code, 0);
  const std::string frames = " -q --fps 5 --size 160x96 --out ";
  const CliResult osmesa =
      RunCli("render " + out.string() + frames + (out / "osmesa").string() + " --gl osmesa");
  ASSERT_EQ(osmesa.exit_code, 0) << osmesa.output;
  setenv("FORMATION_OSMESA_LIBRARY", "/nonexistent/libOSMesa.so.8", 1);
  const CliResult automatic = RunCli("render " + out.string() + frames + (out / "auto").string());
  setenv("FORMATION_EGL_LIBRARY", "/nonexistent/libEGL.so.1", 1);
  const CliResult neither = RunCli("render " + out.string() + frames + (out / "none").string());
  unsetenv("FORMATION_OSMESA_LIBRARY");
  unsetenv("FORMATION_EGL_LIBRARY");
  ASSERT_EQ(automatic.exit_code, 0) << automatic.output;
  EXPECT_NE(ReadFile(out / "osmesa" / "timing.json").find("\"gl\": \"osmesa\""), std::string::npos);
  EXPECT_NE(ReadFile(out / "auto" / "timing.json").find("\"gl\": \"egl\""), std::string::npos);
  for (int frame = 0; frame <= 5; ++frame) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%05d.png", frame);
    const std::string a = ReadFile(out / "osmesa" / name);
    ASSERT_FALSE(a.empty()) << name;
    EXPECT_EQ(a, ReadFile(out / "auto" / name)) << name;
  }
  EXPECT_EQ(neither.exit_code, 1);
  for (const char* package : {"libosmesa6", "libegl1 libegl-mesa0 libgl1-mesa-dri"}) {
    EXPECT_NE(neither.output.find(package), std::string::npos) << neither.output;
  }
  EXPECT_FALSE(fs::exists(out / "none" / "frame_00000.png"));
  const CliResult unknown =
      RunCli("render " + out.string() + frames + (out / "x").string() + " --gl vulkan");
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.output.find("--gl vulkan"), std::string::npos) << unknown.output;
}

TEST(Cli, BadFrameOptionsFailBeforeAnyFrame) {
  const fs::path out = testing::FreshTempDirectory("cli_bad_frames");
  EXPECT_EQ(RunCli("run " + kPaperScene + " --duration 1 --out " + out.string() + " --frames " +
                   (out / "f").string() + " --size huge")
                .exit_code,
            1);
  EXPECT_EQ(RunCli("run " + kPaperScene + " --duration 1 --out " + out.string() + " --frames " +
                   (out / "f").string() + " --camera sideways")
                .exit_code,
            1);
  EXPECT_FALSE(fs::exists(out / "f" / "frame_00000.png"));
  // 2e7 frames of 8192x8192: even at the best compression measured, petabytes.
  const CliResult no_room =
      RunCli("run " + kPaperScene + " --duration 20000 --dt 0.01 --log-every 100 --out " +
             out.string() + " --frames " + (out / "g").string() + " --fps 1000 --size 8192x8192");
  EXPECT_EQ(no_room.exit_code, 1);
  EXPECT_NE(no_room.output.find("20000001 frames of 8192x8192 need at least"), std::string::npos)
      << no_room.output;
  EXPECT_FALSE(fs::exists(out / "g"));
  // Frames in the run's own directory would replace its timing.json.
  const CliResult into_run = RunCli("run " + kPaperScene + " --duration 1 --out " + out.string() +
                                    "/h --frames " + out.string() + "/h/");
  EXPECT_EQ(into_run.exit_code, 1);
  EXPECT_NE(into_run.output.find("frames go in a directory of their own"), std::string::npos)
      << into_run.output;
  ASSERT_EQ(
      RunCli("run " + kPaperScene + " --duration 1 -q --out " + out.string() + "/h").exit_code, 0);
  const std::string timing = ReadFile(out / "h" / "timing.json");
  EXPECT_EQ(RunCli("render " + out.string() + "/h --out " + out.string() + "/h").exit_code, 1);
  EXPECT_EQ(ReadFile(out / "h" / "timing.json"), timing);
  EXPECT_FALSE(fs::exists(out / "h" / "frame_00000.png"));
  const CliResult missing = RunCli("render /nonexistent");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.output.find("/nonexistent"), std::string::npos) << missing.output;
}

}  // namespace
}  // namespace formation

namespace formation {
namespace {

TEST(Cli, CompareNamesAReversingLeaderAndTheMirroredFollowers) {
  // A start of paper_square_limited after which physics reverses and the square forms mirrored.
  const fs::path out = testing::FreshTempDirectory("cli_compare_differences");
  const CliResult result = RunCli("compare " + std::string(FORMATION_SOURCE_DIR) +
                                  "/tests/app/scenes/mirrored_start.yaml --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  ASSERT_TRUE(fs::exists(out / "comparison.json"));
  const std::string json = ReadFile(out / "comparison.json");
  EXPECT_NE(json.find("\"differences\": [\n    \"leader drives backwards"), std::string::npos)
      << json;
  EXPECT_NE(json.find("of the run under bullet, 0 % under ideal."), std::string::npos) << json;
  for (const char* follower : {"f1", "f2", "f3"}) {
    EXPECT_NE(
        json.find(std::string(follower) + " ends on the mirrored side of leader (ahead of it"),
        std::string::npos)
        << follower << "\n"
        << json;
  }
  for (const char* key : {"\"vbar_sign_flips\"", "\"saturated_fraction\"", "\"max_tilt_deg\"",
                          "\"settling_time\"", "\"backwards_fraction\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
  // The printed table ends with the same sentences.
  EXPECT_NE(result.output.find("Where physics departs from the ideal model:\n  - leader drives "
                               "backwards"),
            std::string::npos)
      << result.output;
}

TEST(Cli, CompareOfASceneBothBackendsAgreeOnListsNoDifference) {
  // from_rest: hysteresis and ε = 0.5 keep physics in the ideal run's outcome.
  const fs::path out = testing::FreshTempDirectory("cli_compare_same");
  const CliResult result = RunCli("compare " + std::string(FORMATION_SOURCE_DIR) +
                                  "/scenes/from_rest.yaml --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  ASSERT_TRUE(fs::exists(out / "comparison.json"));
  EXPECT_NE(ReadFile(out / "comparison.json").find("\"differences\": []"), std::string::npos)
      << ReadFile(out / "comparison.json");
  EXPECT_NE(result.output.find("No qualitative difference"), std::string::npos) << result.output;
  // No robot's V̄ changes sign after the first second, on either backend.
  for (const char* backend : {"ideal", "bullet"}) {
    const std::string summary = ReadFile(out / backend / "summary.json");
    for (size_t at = summary.find("\"last_vbar_sign_flip_time\": "); at != std::string::npos;
         at = summary.find("\"last_vbar_sign_flip_time\": ", at + 1)) {
      const std::string value = summary.substr(at + 28, 4);
      if (value != "null") {
        EXPECT_LE(std::stod(value), 1.0) << backend << ": " << summary;
      }
    }
  }
}

// The same scene on all three backends: every robot converges under ODE too, and the engines
// section names the one departure only one engine shows (b1 reversing under ODE when this was
// written) or none; it never calls a departure both engines show the engine's.
TEST(Cli, FromRestConvergesUnderOdeAndTheEnginesSectionSaysWhichEngineDeparts) {
  const fs::path out = testing::FreshTempDirectory("cli_compare_three");
  const CliResult result =
      RunCli("compare " + std::string(FORMATION_SOURCE_DIR) +
             "/scenes/from_rest.yaml --backends ideal,bullet,ode --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("Engines (bullet, ode) against ideal:"), std::string::npos)
      << result.output;
  const std::string summary = ReadFile(out / "ode" / "summary.json");
  for (size_t at = summary.find("\"final_error\": "); at != std::string::npos;
       at = summary.find("\"final_error\": ", at + 1)) {
    EXPECT_LT(std::stod(summary.substr(at + 15, 12)), 0.05) << summary;
  }
  // The count engines.json gives is that of its sentences saying so, and each is printed.
  const std::string engines = ReadFile(out / "engines.json");
  long dependent = 0;
  for (size_t at = engines.find("depends on the engine"); at != std::string::npos;
       at = engines.find("depends on the engine", at + 1)) {
    ++dependent;
  }
  EXPECT_NE(engines.find("\"engine_dependent\": " + std::to_string(dependent)), std::string::npos)
      << engines;
  if (dependent > 0) {
    EXPECT_NE(result.output.find("this departure depends on the engine."), std::string::npos)
        << result.output;
  }
}

TEST(Cli, StartsFromRestUnderThePaperLowSpeedRuleAreWarnedAboutAndTheirFlipsCounted) {
  const fs::path dir = testing::FreshTempDirectory("cli_from_rest_paper");
  fs::create_directories(dir);
  std::string scene = ReadFile(std::string(FORMATION_SOURCE_DIR) + "/scenes/from_rest.yaml");
  const size_t rule = scene.find("low_speed: hysteresis}");
  ASSERT_NE(rule, std::string::npos);
  scene.replace(rule, 21, "low_speed: paper, v_min: 0.05");
  const size_t eps = scene.find("v_min: 0.5,");
  ASSERT_NE(eps, std::string::npos);
  scene.erase(eps, 11);
  std::ofstream(dir / "scene_in.yaml") << scene;
  const CliResult validate = RunCli("validate " + (dir / "scene_in.yaml").string());
  ASSERT_EQ(validate.exit_code, 0) << validate.output;
  EXPECT_NE(validate.output.find("starts with |V| below controller.v_min under low_speed: paper"),
            std::string::npos)
      << validate.output;
  const CliResult run = RunCli("run " + (dir / "scene_in.yaml").string() +
                               " --backend bullet --duration 5 --out " + (dir / "run").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string summary = ReadFile(dir / "run" / "summary.json");
  EXPECT_NE(summary.find("starts with |V| below controller.v_min"), std::string::npos) << summary;
  // Someone's sign flipped: a count other than 0 in some robot's entry.
  long flips = 0;
  for (size_t at = summary.find("\"vbar_sign_flips\": "); at != std::string::npos;
       at = summary.find("\"vbar_sign_flips\": ", at + 1)) {
    flips += std::stol(summary.substr(at + 19));
  }
  EXPECT_GT(flips, 0) << summary;
  // The warning is the paper's law's (its V̄): robots at rest on another law are not named.
  const CliResult other_law = RunCli("validate " + (dir / "scene_in.yaml").string() +
                                     " --set 'followers[*].controller.law=lpsi'");
  ASSERT_EQ(other_law.exit_code, 0) << other_law.output;
  EXPECT_EQ(other_law.output.find("followers["), std::string::npos) << other_law.output;
}

}  // namespace
}  // namespace formation

namespace formation {
namespace {

TEST(Cli, OptionsAUserGetsWrongAreRefusedWithWhatTheyMeant) {
  const std::string sweep =
      std::string(FORMATION_SOURCE_DIR) + "/sweeps/disturbance_robustness.yaml";
  const CliResult empty_out = RunCli("run " + kPaperScene + " --out ''");
  EXPECT_EQ(empty_out.exit_code, 1);
  EXPECT_NE(empty_out.output.find("--out: an empty path"), std::string::npos) << empty_out.output;
  // A shard count beyond an int was read as another number that passed the check.
  const CliResult shard = RunCli("sweep " + sweep + " --dry-run --shard 1/1000000000000");
  EXPECT_EQ(shard.exit_code, 1);
  EXPECT_NE(shard.output.find("N = 1000000000000 shards; at most 1000000"), std::string::npos)
      << shard.output;
  // A file where the run directory should be: no "wrote" before the error.
  const fs::path file = testing::FreshTempDirectory("cli_out_is_a_file");
  std::ofstream(file) << "mine\n";
  const CliResult on_file = RunCli("run " + kPaperScene + " --duration 1 --out " + file.string());
  EXPECT_EQ(on_file.exit_code, 1);
  EXPECT_NE(on_file.output.find("exists and is not a directory"), std::string::npos);
  EXPECT_EQ(on_file.output.find("wrote"), std::string::npos) << on_file.output;
  EXPECT_EQ(testing::ReadFile(file), "mine\n");
  // A directory that cannot be made is an output that cannot be written, not a full disk.
  const CliResult proc = RunCli("run " + kPaperScene + " --duration 1 --out /proc/self/run");
  EXPECT_EQ(proc.exit_code, 4);
  EXPECT_NE(proc.output.find("/proc/self/run: cannot create the directory"), std::string::npos)
      << proc.output;
  EXPECT_EQ(proc.output.find("free"), std::string::npos) << proc.output;
  // A dangling symbolic link where the directory should be is named as one.
  const fs::path link = testing::FreshTempDirectory("cli_out_dangling_link");
  fs::create_symlink(link.string() + "_target_that_does_not_exist", link);
  const CliResult dangling = RunCli("run " + kPaperScene + " --duration 1 -q --out " + link.string());
  EXPECT_EQ(dangling.exit_code, 1) << dangling.output;
  EXPECT_NE(dangling.output.find(link.string() + ": a symbolic link to "), std::string::npos)
      << dangling.output;
  EXPECT_EQ(dangling.output.find("File exists"), std::string::npos) << dangling.output;
  fs::remove(link);
  // Every command gives the same exit code for it.
  const fs::path run_dir = testing::FreshTempDirectory("cli_unwritable_outputs");
  ASSERT_EQ(RunCli("run " + kPaperScene + " --duration 1 -q --out " + run_dir.string()).exit_code,
            0);
  for (const std::string& command :
       {"compare " + kPaperScene + " --duration 1 -q --out /proc/self/run",
        "sweep " + std::string(FORMATION_SOURCE_DIR) +
            "/sweeps/disturbance_robustness.yaml -q --out /proc/self/run",
        "run " + kPaperScene + " --duration 1 -q --force --out " + run_dir.string() +
            " --frames /proc/self/run --size 64x36",
        "render " + run_dir.string() + " -q --size 64x36 --out /proc/self/run"}) {
    const CliResult result = RunCli(command);
    EXPECT_EQ(result.exit_code, 4) << command << "\n" << result.output;
    EXPECT_NE(result.output.find("/proc/self/run: cannot create"), std::string::npos)
        << command << "\n" << result.output;
  }
}

// 2000 bases, each merging the one before (74 KB): the merged document holds 2 million
// entries. Merging costs what it makes: it validates within 300 MB resident (it took 854 MB,
// and 12 s, when each merge looked its keys up one by one and resolved every alias again).
TEST(Cli, AChainOfMergeKeysCostsItsOutputNotItsCube) {
  const fs::path dir = testing::FreshTempDirectory("cli_merge_chain");
  fs::create_directories(dir);
  std::ofstream yaml(dir / "chain.yaml");
  yaml << "name: merge-chain\nx-m0: &m0 {distance: -1}\n";
  for (int i = 1; i < 2000; ++i) {
    yaml << "x-m" << i << ": &m" << i << " {<<: *m" << i - 1 << ", k" << i << ": 1}\n";
  }
  yaml << "time: {duration: 1.0, dt: 0.01, log_every: 0.01}\n"
          "leader: {name: l, start: {x: 0, y: 0}, path: {x: t, y: '0'}}\n"
          "followers:\n  - {name: f, distance: 1, angle: 0, start: {x: -1, y: 0}}\n"
          "x-last: {<<: *m1999}\n";  // the whole chain merged once more
  yaml.close();
  const CliResult valid = testing::RunFormation("validate " + (dir / "chain.yaml").string());
  EXPECT_EQ(valid.exit_code, 0) << valid.output.substr(0, 2000);
  // The largest resident set of any process this test has waited for: the validate (this
  // test runs alone in its process under CTest). Pages touched, not address space reserved,
  // so it does not grow with the machine's cores or thread stacks.
  struct rusage usage {};
  ASSERT_EQ(getrusage(RUSAGE_CHILDREN, &usage), 0);
#if !defined(__SANITIZE_ADDRESS__)  // AddressSanitizer's shadow memory is resident too
  EXPECT_LT(usage.ru_maxrss, 300 * 1000) << "kB resident";
#endif
  // A chain whose keys a follower takes: angle comes down 1999 merges from the first base, and
  // each base's own distance wins over the one it merges.
  std::ofstream follower(dir / "follower.yaml");
  follower << "name: merge-chain\nx-m0: &m0 {angle: 0.25, distance: 1}\n";
  for (int i = 1; i < 2000; ++i) {
    follower << "x-m" << i << ": &m" << i << " {<<: *m" << i - 1 << ", distance: " << i << "}\n";
  }
  follower << "time: {duration: 0.02, dt: 0.01, log_every: 0.01}\n"
              "leader: {name: l, start: {x: 0, y: 0}, path: {x: t, y: '0'}}\n"
              "followers:\n  - {<<: *m1999, name: f, start: {x: -1, y: 0}}\n";
  follower.close();
  const CliResult run = testing::RunFormation(
      "run " + (dir / "follower.yaml").string() + " -q --out " + (dir / "run").string());
  ASSERT_EQ(run.exit_code, 0) << run.output.substr(0, 2000);
  const std::string resolved = ReadFile(dir / "run" / "scene.yaml");
  EXPECT_NE(resolved.find("distance: 1999"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("angle: 0.25"), std::string::npos) << resolved;
}

TEST(Cli, TheResultLineSaysWhichRobotsDidNotSettleBesideOk) {
  const fs::path out = testing::FreshTempDirectory("cli_chain8");
  const CliResult result = RunCli("run " + std::string(FORMATION_SOURCE_DIR) +
                                  "/tests/app/scenes/chain8.yaml --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  // r7 and r8 end metres from their slots, r0-r5 settle within 5 s; r6 gets under 5 cm only
  // near the end (59.5 s here), so which side of the line it falls is left to the summary,
  // which the line must agree with.
  const std::string summary = ReadFile(out / "summary.json");
  int settled = 0;
  std::string unsettled;
  for (int r = 0; r <= 8; ++r) {
    const size_t at = summary.find("\"name\": \"r" + std::to_string(r) + "\"");
    ASSERT_NE(at, std::string::npos) << summary;
    const size_t time = summary.find("\"settling_time\": ", at);
    const bool held = summary.compare(time + 17, 4, "null") != 0;
    settled += held;
    if (!held) unsettled += (unsettled.empty() ? "r" : ", r") + std::to_string(r);
    if (r <= 5) {
      EXPECT_TRUE(held) << "r" << r;
    }
    if (r >= 7) {
      EXPECT_FALSE(held) << "r" << r;
    }
  }
  EXPECT_NE(result.output.find("chain8 [ideal]: ok at t = 60 s; " + std::to_string(settled) +
                               " of 9 robots settled within 5 cm (not " + unsettled +
                               "); final |e|"),
            std::string::npos)
      << result.output;
  const CliResult paper = RunCli("run " + kPaperScene + " --out " + out.string() + " --force");
  EXPECT_NE(paper.output.find(": ok at t = 60 s; all 4 robots settled within 5 cm;"),
            std::string::npos)
      << paper.output;
}

TEST(Cli, TheResultLineOfALargeFormationNamesAFewRobotsAndTheWorst) {
  std::string yaml =
      "name: wide\ntime: {duration: 0.1, dt: 0.01, log_every: 0.01}\n"
      "leader: {name: leader, start: {x: 0, y: 0, v: 0.5, theta: 0}, path: {x: t, y: '0'}}\n"
      "followers:\n";
  for (int i = 0; i < 40; ++i) {
    yaml += "  - {name: f" + std::to_string(i) +
            ", distance: 1, angle: " + std::to_string(0.1 * i) +
            ", start: {x: " + std::to_string(-1 - i) + ", y: 0, v: 0.5, theta: 0}}\n";
  }
  const fs::path dir = testing::FreshTempDirectory("cli_wide");
  fs::create_directories(dir);
  std::ofstream(dir / "wide.yaml") << yaml;
  const CliResult result =
      RunCli("run " + (dir / "wide.yaml").string() + " --out " + (dir / "run").string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("f6 "), std::string::npos) << result.output;
  EXPECT_EQ(result.output.find("f20 "), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("(33 more; the largest: f39 "), std::string::npos) << result.output;
}

}  // namespace
}  // namespace formation

#include <sys/resource.h>
#include <sys/wait.h>

namespace formation {
namespace {

TEST(Cli, AMillionFollowersAreRefusedWhileReadingWithoutBuildingThem) {
  const fs::path dir = testing::FreshTempDirectory("cli_million");
  fs::create_directories(dir);
  for (const bool as_mapping : {false, true}) {
    const fs::path file = dir / (as_mapping ? "mapping.yaml" : "list.yaml");
    {
      std::ofstream out(file);
      out << "name: huge\nleader: {name: l, start: {x: 0, y: 0, v: 0, theta: 0}, path: {x: t, "
             "y: '0'}}\nfollowers:\n";
      for (int i = 0; i < 1000000; ++i) {
        if (as_mapping) {
          out << "  f" << i << ": {distance: 1}\n";
        } else {
          out << "- {name: f" << i << ", distance: 1, angle: 0}\n";
        }
      }
    }
    // The child's peak memory, from the kernel.
    const std::string command = std::string(FORMATION_BINARY) + " validate " + file.string() +
                                " > " + (dir / "out.txt").string() + " 2>&1";
    const pid_t child = fork();
    if (child == 0) {
      execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    int status = 0;
    struct rusage usage {};
    ASSERT_EQ(wait4(child, &status, 0, &usage), child);
    const std::string output = testing::ReadFile(dir / "out.txt");
    EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 1) << output;
    // Stopped at the entry past the limit: the rest of the document was never read.
    EXPECT_NE(output.find(file.string() + ":100004:"), std::string::npos) << output;
    EXPECT_NE(output.find("followers: lists more than 100000 robots"), std::string::npos) << output;
    EXPECT_LT(usage.ru_maxrss, 500 * 1024) << "peak KB";  // was 7.1 GB
  }
}

}  // namespace
}  // namespace formation
