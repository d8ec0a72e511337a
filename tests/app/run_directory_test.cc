// Run directories under a hostile but realistic user: two writers at once, kill -9 at random
// moments, directories holding the user's own files, --force over an earlier run's frames and
// figures, nohup and `trap '' INT`, a killed sweep resumed. Each must end with one run's files
// and nothing of the user's lost.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>

#include "test_util.h"

namespace formation {
namespace {

namespace fs = std::filesystem;

using testing::BackgroundFormation;
using testing::FreshTempDirectory;
using testing::ReadFile;
using testing::RunFormation;

const std::string kScenes = std::string(FORMATION_SOURCE_DIR) + "/scenes/";

int ExitCode(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; }

// The text between `open` and the next `close` after it in `text`, or "".
std::string Between(const std::string& text, const std::string& open, char close) {
  const size_t start = text.find(open);
  if (start == std::string::npos) return "";
  const size_t end = text.find(close, start + open.size());
  return end == std::string::npos ? "" : text.substr(start + open.size(), end - start - open.size());
}

// The hash scene.yaml's first line gives its source ("... (fnv1a64:...)").
std::string SceneYamlHash(const fs::path& dir) {
  const std::string hash = Between(ReadFile(dir / "scene.yaml"), "(fnv1a64:", ')');
  return hash.empty() ? "" : "fnv1a64:" + hash;
}

std::string SummaryField(const fs::path& dir, const std::string& key) {
  return Between(ReadFile(dir / "summary.json"), "\"" + key + "\": \"", '"');
}

std::set<std::string> Names(const fs::path& dir) {
  std::set<std::string> names;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(dir, error)) {
    names.insert(entry.path().filename().string());
  }
  return names;
}

// Both writers start at once, and each pauses as soon as it holds the directory
// (FORMATION_TEST_HOLD, src/common/test_hold.h): whichever claims it first holds it until the
// other has been refused, so the overlap is certain on any machine, at any speed or load.
TEST(RunDirectory, TwoWritersStartedAtOnceNeverMixTheirFiles) {
  const fs::path root = FreshTempDirectory("run_directory_two_writers");
  fs::create_directories(root);
  for (int attempt = 0; attempt < 10; ++attempt) {
    const std::string n = std::to_string(attempt);
    const fs::path out = root / ("d" + n);
    const fs::path log_a = root / ("a" + n + ".txt"), log_b = root / ("b" + n + ".txt");
    const fs::path hold_a = root / ("hold_a" + n), hold_b = root / ("hold_b" + n);
    // Two different scenes on two backends, so that a mixed directory would show.
    BackgroundFormation a({"run", kScenes + "paper_square.yaml", "--backend", "bullet",
                           "--duration", "1", "--out", out.string(), "-q"},
                          testing::HoldAt("claimed", hold_a) + "exec 2>'" + log_a.string() + "';");
    BackgroundFormation b({"run", kScenes + "paper_square_limited.yaml", "--duration", "2",
                           "--out", out.string(), "-q"},
                          testing::HoldAt("claimed", hold_b) + "exec 2>'" + log_b.string() + "';");
    ASSERT_TRUE(a.started() && b.started());
    ASSERT_TRUE(testing::WaitUntil([&] { return fs::exists(hold_a) || fs::exists(hold_b); }))
        << "attempt " << attempt << ": neither writer claimed the directory\n"
        << ReadFile(log_a) << ReadFile(log_b);
    const bool a_ran = fs::exists(hold_a);
    BackgroundFormation& winner = a_ran ? a : b;
    BackgroundFormation& loser = a_ran ? b : a;
    const fs::path loser_hold = a_ran ? hold_b : hold_a;
    // The winner holds the directory until the loser is done: the loser must be refused.
    ASSERT_TRUE(testing::WaitUntil([&] { return loser.Ended() || fs::exists(loser_hold); }));
    ASSERT_FALSE(fs::exists(loser_hold)) << "attempt " << attempt << ": both writers hold " << out;
    EXPECT_EQ(ExitCode(loser.Wait()), 1) << "attempt " << attempt;
    EXPECT_FALSE(winner.Ended()) << "attempt " << attempt << ": the winner did not wait";
    const std::string refusal = ReadFile(a_ran ? log_b : log_a);
    EXPECT_NE(refusal.find(out.string() + ": in use by process " + std::to_string(winner.pid())),
              std::string::npos)
        << refusal;
    fs::remove(a_ran ? hold_a : hold_b);
    EXPECT_EQ(ExitCode(winner.Wait()), 0) << ReadFile(a_ran ? log_a : log_b);
    // Every file from the run that ran.
    EXPECT_EQ(SummaryField(out, "scene_hash"), SceneYamlHash(out));
    EXPECT_EQ(SummaryField(out, "backend"), a_ran ? "bullet" : "ideal");
    EXPECT_EQ(fs::exists(out / "tracker.csv"), a_ran);
    EXPECT_FALSE(fs::exists(out / "unfinished.json"));
    EXPECT_NE(ReadFile(out / "scene.yaml").find(a_ran ? "paper_square.yaml" : "paper_square_limited"),
              std::string::npos);
  }
}

// What a kill left in `out` must read as an unfinished run: refused by a plain run, named by
// report, and replaced whole by --force.
void ExpectUnfinishedUntilReplaced(const fs::path& out) {
  ASSERT_TRUE(fs::exists(out / "unfinished.json")) << out;
  const testing::CommandResult again =
      RunFormation("run " + kScenes + "paper_square_limited.yaml --duration 1 -q --out " +
                   out.string());
  EXPECT_EQ(again.exit_code, 1) << again.output;
  EXPECT_NE(again.output.find(out.string() + ": an unfinished run"), std::string::npos)
      << again.output;
  const testing::CommandResult report = RunFormation("report " + out.string());
  EXPECT_EQ(report.exit_code, 1) << report.output;
  EXPECT_NE(report.output.find("unfinished"), std::string::npos) << report.output;
  EXPECT_EQ(report.output.find("Traceback"), std::string::npos) << report.output;
  // Replaced: an ideal run without frames, so nothing of the killed Bullet run may stay.
  const testing::CommandResult forced =
      RunFormation("run " + kScenes + "paper_square_limited.yaml --duration 1 -q --force --out " +
                   out.string());
  ASSERT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_EQ(Names(out), (std::set<std::string>{".formation", "scene.yaml", "summary.json",
                                               "timing.json", "trajectory.csv"}))
      << out;
  EXPECT_EQ(SummaryField(out, "backend"), "ideal");
}

std::vector<std::string> KilledRunArguments(const fs::path& out) {
  return {"run", kScenes + "paper_square_limited.yaml", "--backend", "bullet", "--duration", "2",
          "--out", out.string(), "-q", "--frames", (out / "frames").string(), "--size", "160x90",
          "--fps", "10"};
}

// The kill moments are drawn inside the run as long as it lasts on this machine: the same run
// is timed first, and a moment that still came after the end (the machine got faster) is
// drawn again from a shorter span. The last moments, while logs and frames are closed and
// while the summary is written, are reached for certain by pausing there.
TEST(RunDirectory, ARunKilledAtAnyMomentIsUnfinishedUntilReplacedWithForce) {
  const fs::path root = FreshTempDirectory("run_directory_kill");
  double span_ms = 0;  // from unfinished.json's first byte to the end of the run
  {
    const fs::path out = root / "timed";
    BackgroundFormation run(KilledRunArguments(out));
    ASSERT_TRUE(run.started());
    ASSERT_TRUE(run.WaitForFile(out / "unfinished.json", 1));
    const auto begun = std::chrono::steady_clock::now();
    ASSERT_EQ(ExitCode(run.Wait()), 0);
    span_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begun)
                  .count();
  }
  std::mt19937 random(24);  // the same fractions of the run every time
  std::uniform_real_distribution<double> fraction(0.0, 1.0);
  const int wanted = 12;
  int killed = 0, late = 0;
  for (int attempt = 0; killed < wanted && attempt < 60; ++attempt) {
    const fs::path out = root / ("d" + std::to_string(attempt));
    {
      BackgroundFormation run(KilledRunArguments(out));
      ASSERT_TRUE(run.started());
      ASSERT_TRUE(run.WaitForFile(out / "unfinished.json", 1));
      std::this_thread::sleep_for(
          std::chrono::microseconds(static_cast<long>(fraction(random) * span_ms * 1000)));
      run.Signal(SIGKILL);
      run.Wait();
    }
    if (fs::exists(out / "summary.json") && !fs::exists(out / "unfinished.json")) {
      ++late;  // it finished first: a whole run. Draw from a shorter span.
      span_ms *= 0.7;
      continue;
    }
    ++killed;
    ExpectUnfinishedUntilReplaced(out);
  }
  EXPECT_EQ(killed, wanted) << late << " moments came after the run's end";
  std::printf("%d runs killed inside a run of %.0f ms (%d drawn again after it ended)\n", killed,
              span_ms, late);
  for (const char* point : {"finishing", "summary"}) {
    const fs::path out = root / point;
    const fs::path hold = root / (std::string("hold_") + point);
    BackgroundFormation run(KilledRunArguments(out), testing::HoldAt(point, hold));
    ASSERT_TRUE(run.started());
    ASSERT_TRUE(testing::WaitUntil([&] { return fs::exists(hold) || run.Ended(); }));
    ASSERT_TRUE(fs::exists(hold)) << point << ": the run ended before it";
    run.Signal(SIGKILL);
    run.Wait();
    EXPECT_FALSE(fs::exists(out / "summary.json")) << point;
    ExpectUnfinishedUntilReplaced(out);
  }
}

TEST(RunDirectory, FilesFormationDidNotWriteAreNeverTouched) {
  const fs::path root = FreshTempDirectory("run_directory_user_files");
  const std::string run = "run " + kScenes + "paper_square.yaml --duration 1 -q --out ";
  // A directory of the user's own, with a file of a name formation writes.
  const fs::path mine = root / "mine";
  fs::create_directories(mine);
  std::ofstream(mine / "trajectory.csv") << "my own data\n";
  for (const char* force : {"", " --force"}) {
    const testing::CommandResult result = RunFormation(run + mine.string() + force);
    EXPECT_EQ(result.exit_code, 1) << result.output;
    EXPECT_NE(result.output.find((mine / "trajectory.csv").string() + ": not written by formation"),
              std::string::npos)
        << result.output;
    EXPECT_EQ(ReadFile(mine / "trajectory.csv"), "my own data\n");
    EXPECT_EQ(Names(mine), std::set<std::string>{"trajectory.csv"});  // no lock put in either
  }
  // Commands that add to a result (figures, frames, a page) put nothing into a folder of the
  // user's, not even the lock file: with one, a later `run --force` would replace the user's
  // file.
  for (const std::string command : {"plot", "render", "report"}) {
    const testing::CommandResult result = RunFormation(command + " " + mine.string());
    EXPECT_EQ(result.exit_code, 1) << command << "\n" << result.output;
    EXPECT_NE(result.output.find(mine.string() + ": not a run, comparison or sweep directory"),
              std::string::npos)
        << command << "\n" << result.output;
    EXPECT_EQ(Names(mine), std::set<std::string>{"trajectory.csv"}) << command;
    const testing::CommandResult forced = RunFormation(run + mine.string() + " --force");
    EXPECT_EQ(forced.exit_code, 1) << forced.output;
    EXPECT_EQ(ReadFile(mine / "trajectory.csv"), "my own data\n") << command;
  }
  // A run directory the user added a file to.
  const fs::path run_dir = root / "run";
  ASSERT_EQ(RunFormation(run + run_dir.string()).exit_code, 0);
  std::ofstream(run_dir / "notes.txt") << "keep me\n";
  for (const char* force : {"", " --force"}) {
    const testing::CommandResult result = RunFormation(run + run_dir.string() + force);
    EXPECT_EQ(result.exit_code, 1) << result.output;
    EXPECT_NE(result.output.find((run_dir / "notes.txt").string() + ": not a file formation "
                                                                     "writes here"),
              std::string::npos)
        << result.output;
    EXPECT_EQ(ReadFile(run_dir / "notes.txt"), "keep me\n");
    EXPECT_TRUE(fs::exists(run_dir / "summary.json"));
  }
  // A frames directory with a file of the user's.
  const fs::path frames = root / "frames";
  fs::create_directories(frames);
  std::ofstream(frames / "poster.png") << "not a frame\n";
  const testing::CommandResult render =
      RunFormation("render " + run_dir.string() + " -q --size 64x36 --out " + frames.string());
  EXPECT_EQ(render.exit_code, 1) << render.output;
  EXPECT_EQ(ReadFile(frames / "poster.png"), "not a frame\n");
}

TEST(RunDirectory, ForceLeavesOneRunWithoutTheEarlierFramesOrFigures) {
  const fs::path out = FreshTempDirectory("run_directory_force");
  const std::string run = "run " + kScenes + "paper_square.yaml --duration 1 -q --out " +
                          out.string();
  ASSERT_EQ(
      RunFormation(run + " --frames " + (out / "frames").string() + " --size 64x36 --fps 5")
          .exit_code,
      0);
  // Figures and a video as `plot` and `--video` name them (made here without matplotlib or
  // ffmpeg).
  std::ofstream(out / "trajectories.png") << "figure\n";
  std::ofstream(out / "movie.mp4") << "video\n";
  std::ofstream(out / "report.html") << "page\n";
  ASSERT_TRUE(fs::exists(out / "frames" / "frame_00000.png"));
  const testing::CommandResult plain = RunFormation(run);
  EXPECT_EQ(plain.exit_code, 1) << plain.output;
  EXPECT_NE(plain.output.find("already holds a run (summary.json)"), std::string::npos);
  ASSERT_EQ(RunFormation(run + " --force").exit_code, 0);
  EXPECT_EQ(Names(out), (std::set<std::string>{".formation", "scene.yaml", "summary.json",
                                               "timing.json", "trajectory.csv"}));
}

TEST(RunDirectory, ARunUnderNohupOrAnIgnoredInterruptCompletes) {
  const fs::path root = FreshTempDirectory("run_directory_ignored_signals");
  struct Case {
    std::string name, shell_prefix, launcher;
    std::vector<int> signals;
    int exit_code;
  };
  const std::vector<Case> cases = {
      {"trap", "trap '' HUP INT;", "", {SIGHUP, SIGINT}, 0},
      {"nohup", "exec >/dev/null 2>&1;", "nohup", {SIGHUP}, 0},
      // Without either, a SIGHUP stops the run cleanly: the check that the signal arrives.
      {"plain", "", "", {SIGHUP}, 130},
  };
  for (const Case& each : cases) {
    const fs::path out = root / each.name;
    BackgroundFormation process({"run", kScenes + "paper_square_limited.yaml", "--backend",
                                 "bullet", "--duration", "4", "--out", out.string(), "-q"},
                                each.shell_prefix, each.launcher);
    ASSERT_TRUE(process.started());
    ASSERT_TRUE(process.WaitForFile(out / "trajectory.csv", 1)) << each.name;
    // Stopped before the signals, so that they land inside the run for certain.
    ASSERT_TRUE(process.Pause()) << each.name << ": it ended before the signals";
    ASSERT_FALSE(fs::exists(out / "summary.json")) << each.name;
    for (const int signal : each.signals) process.Signal(signal);
    process.Resume();
    EXPECT_EQ(ExitCode(process.Wait()), each.exit_code) << each.name;
    EXPECT_NE(ReadFile(out / "summary.json")
                  .find(each.exit_code == 0 ? "\"status\": \"ok\"" : "\"status\": \"interrupted\""),
              std::string::npos)
        << each.name;
  }
}

TEST(RunDirectory, AResumedSweepRemovesTheCasesOfAKilledOne) {
  const fs::path out = FreshTempDirectory("run_directory_sweep");
  const std::string sweep = std::string(FORMATION_SOURCE_DIR) + "/sweeps/disturbance_robustness.yaml";
  {
    BackgroundFormation first({"sweep", sweep, "--out", out.string(), "-q", "-j", "2"});
    ASSERT_TRUE(first.started());
    // Killed while its first cases are being written.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    bool writing = false;
    while (!writing && std::chrono::steady_clock::now() < deadline) {
      for (const std::string& name : Names(out / "cases")) {
        writing = writing || name.find(".tmp.") != std::string::npos;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_TRUE(writing);
    first.Signal(SIGKILL);
    first.Wait();
  }
  // A second writer while one runs is refused; a resumed one clears what the dead one left.
  BackgroundFormation resumed({"sweep", sweep, "--out", out.string(), "-q", "-j", "1"});
  ASSERT_TRUE(resumed.started());
  bool cleared = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!cleared && std::chrono::steady_clock::now() < deadline) {
    cleared = true;
    for (const std::string& name : Names(out / "cases")) {
      // The live process's own temporary case is named by its pid.
      if (name.find(".tmp.") != std::string::npos &&
          name.find(".tmp." + std::to_string(resumed.pid()) + ".") == std::string::npos) {
        cleared = false;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_TRUE(cleared);
  // Stopped while it holds the directory (its first of 40 cases at most), so that the second
  // writer below meets it for certain.
  ASSERT_TRUE(resumed.Pause()) << "the resumed sweep ended before the second writer";
  const testing::CommandResult second =
      RunFormation("sweep " + sweep + " -q --out " + out.string());
  EXPECT_EQ(second.exit_code, 1) << second.output;
  EXPECT_NE(second.output.find(": in use by process " + std::to_string(resumed.pid())),
            std::string::npos)
      << second.output;
  resumed.Signal(SIGTERM);
  resumed.Resume();
  EXPECT_EQ(ExitCode(resumed.Wait()), 130);
}

// A copy of `from` with `file` cut to its first `bytes` bytes, or replaced by `text`.
fs::path Damaged(const fs::path& from, const fs::path& to, const std::string& file,
                 std::uintmax_t bytes, const std::string& text = "") {
  fs::remove_all(to);
  fs::copy(from, to, fs::copy_options::recursive);
  if (text.empty()) {
    fs::resize_file(to / file, bytes);
  } else {
    std::ofstream(to / file, std::ios::trunc) << text;
  }
  return to;
}

TEST(RunDirectory, DamagedFilesAreNamedWithTheirLineAndNoTraceback) {
  if (testing::SkipWithoutPython()) GTEST_SKIP() << "needs /usr/bin/python3 with matplotlib";
  const fs::path root = FreshTempDirectory("run_directory_damaged");
  const fs::path good = root / "good";
  ASSERT_EQ(RunFormation("compare " + kScenes + "paper_square_limited.yaml --duration 2 -q --out " +
                         good.string())
                .exit_code,
            0);
  struct Case {
    std::string file, text;
    std::uintmax_t bytes;
    std::vector<std::string> commands;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"bullet/trajectory.csv", "", 30000, {"plot", "report", "render"}, "trajectory.csv:"},
      {"bullet/tracker.csv", "", 7000, {"report"}, "tracker.csv: the last row is cut short"},
      {"comparison.csv", "", 5000, {"plot", "report"}, "comparison.csv:"},
      {"ideal/summary.json", "{\"status\": ", 0, {"plot", "report"},
       "summary.json:1:12: not valid JSON"},
      {"comparison.json", "{bad", 0, {"report"}, "comparison.json:1:2: not valid JSON"},
  };
  int index = 0;
  for (const Case& each : cases) {
    for (const std::string& command : each.commands) {
      const fs::path dir = Damaged(good, root / ("d" + std::to_string(index++)), each.file,
                                   each.bytes, each.text);
      const testing::CommandResult result =
          RunFormation(command + " " + dir.string() + (command == "render" ? " --size 64x36" : ""));
      EXPECT_EQ(result.exit_code, 1) << command << " " << each.file << "\n" << result.output;
      EXPECT_NE(result.output.find(each.says), std::string::npos)
          << command << " " << each.file << "\n" << result.output;
      EXPECT_EQ(result.output.find("Traceback"), std::string::npos) << result.output;
    }
  }
  // The undamaged directory gets its page: the failures above are the damage.
  EXPECT_EQ(RunFormation("plot " + good.string()).exit_code, 0);
}

}  // namespace
}  // namespace formation
