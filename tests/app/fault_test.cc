// Faults during a run, as a user meets them: Ctrl-C or a SIGTERM from a job scheduler in the
// middle of a run, a comparison or a render, and a log that stops fitting on the disk. Each
// must end with the output written so far, whole, and an exit code that says what happened.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "test_util.h"

namespace formation {
namespace {

namespace fs = std::filesystem;

using testing::BackgroundFormation;
using testing::ReadFile;

const std::string kScenes = std::string(FORMATION_SOURCE_DIR) + "/scenes/";
// Two trajectory.csv blocks: the run is well under way, and far from its end.
constexpr std::uintmax_t kUnderWay = 64 * 1024;

// Sends `signal` to `process` at a moment when `unfinished` (what it writes at its end) does
// not exist yet: stopped first, so that the signal lands inside the run for certain however
// fast or loaded the machine is, then let go to take it.
void SignalMidRun(BackgroundFormation& process, int signal, const fs::path& unfinished) {
  ASSERT_TRUE(process.Pause()) << "it ended before the signal";
  ASSERT_FALSE(fs::exists(unfinished)) << "it got to the end before the signal";
  process.Signal(signal);
  process.Resume();
}
// trajectory.csv of paper_square_limited: 4 robots every 10 ms for 60 s, and the header.
constexpr long kFullLogRows = 4 * 6001 + 1;

// Every row of a CSV log whole (as many fields as its header, ending in a newline); the row
// count.
long ExpectWholeRows(const fs::path& csv) {
  const std::string text = ReadFile(csv);
  EXPECT_FALSE(text.empty()) << csv;
  if (text.empty()) return 0;
  EXPECT_EQ(text.back(), '\n') << csv << " ends inside a row";
  std::stringstream rows(text);
  const auto commas = std::count(text.begin(), text.begin() + text.find('\n'), ',');
  long count = 0;
  for (std::string row; std::getline(rows, row); ++count) {
    EXPECT_EQ(std::count(row.begin(), row.end(), ','), commas) << csv << " row " << count + 1;
  }
  return count;
}

// The frames in `dir` are frame_00000.png ... frame_{n-1}.png with nothing else (no temporary
// files), each a whole PNG (signature first, IEND chunk last); returns n.
int ExpectWholeFrames(const fs::path& dir) {
  std::set<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    names.insert(entry.path().filename().string());
  }
  const std::string signature = "\x89PNG\r\n\x1a\n";
  const std::string iend = std::string("IEND\xae\x42\x60\x82", 8);
  int n = 0;
  for (;; ++n) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%05d.png", n);
    if (!names.count(name)) break;
    const std::string png = ReadFile(dir / name);
    EXPECT_EQ(png.compare(0, signature.size(), signature), 0) << name;
    EXPECT_TRUE(png.size() > iend.size() &&
                png.compare(png.size() - iend.size(), iend.size(), iend) == 0)
        << name << " is not a whole PNG";
  }
  names.erase(".formation");  // the lock every writer of a directory holds
  // The sequence's timing.json counts the frames that were written.
  if (names.erase("timing.json")) {
    EXPECT_NE(ReadFile(dir / "timing.json").find("\"frames\": " + std::to_string(n) + ","),
              std::string::npos);
  }
  EXPECT_EQ(names.size(), static_cast<size_t>(n))
      << "files besides frame_00000.png ... and timing.json in " << dir << ", e.g. "
      << *names.rbegin();
  return n;
}

int ExitCode(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; }

class StopSignal : public ::testing::TestWithParam<int> {};

TEST_P(StopSignal, EndsABulletRunCleanlyWithItsLogAndSummary) {
  const fs::path out = testing::FreshTempDirectory("fault_run_" + std::to_string(GetParam()));
  BackgroundFormation run({"run", kScenes + "paper_square_limited.yaml", "--backend", "bullet",
                           "-q", "--out", out.string()});
  ASSERT_TRUE(run.started());
  ASSERT_TRUE(run.WaitForFile(out / "trajectory.csv", kUnderWay));
  SignalMidRun(run, GetParam(), out / "summary.json");
  EXPECT_EQ(ExitCode(run.Wait()), 130);
  const std::string summary = ReadFile(out / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"interrupted\""), std::string::npos) << summary;
  const long rows = ExpectWholeRows(out / "trajectory.csv");
  EXPECT_GT(rows, 4);
  EXPECT_LT(rows, kFullLogRows);  // stopped before the end
  ExpectWholeRows(out / "tracker.csv");
}

TEST_P(StopSignal, EndsARenderWithOnlyWholeFrames) {
  const fs::path dir = testing::FreshTempDirectory("fault_render_" + std::to_string(GetParam()));
  ASSERT_EQ(testing::RunFormation("run " + kScenes + "paper_square.yaml -q --out " +
                                  (dir / "run").string())
                .exit_code,
            0);
  BackgroundFormation render({"render", (dir / "run").string(), "--size", "320x180", "-q", "--out",
                              (dir / "frames").string()});
  ASSERT_TRUE(render.started());
  ASSERT_TRUE(render.WaitForFile(dir / "frames" / "frame_00020.png", 1));
  SignalMidRun(render, GetParam(), dir / "frames" / "timing.json");
  EXPECT_EQ(ExitCode(render.Wait()), 130);
  const int frames = ExpectWholeFrames(dir / "frames");
  EXPECT_GT(frames, 20);
  EXPECT_LT(frames, 1801);  // 60 s at 30 frames/s, had it finished
}

// Stopped while it draws the figures: the page is not written, and the strip's temporary
// directory does not stay behind.
TEST_P(StopSignal, EndsAReportWithoutAPageOrLeftovers) {
  const fs::path dir = testing::FreshTempDirectory("fault_report_" + std::to_string(GetParam()));
  ASSERT_EQ(testing::RunFormation("run " + kScenes + "paper_square.yaml -q --out " +
                                  (dir / "run").string())
                .exit_code,
            0);
  const fs::path temporary = dir / "tmp";
  fs::create_directories(temporary);
  BackgroundFormation report({"report", (dir / "run").string(), "-q"},
                             "TMPDIR=" + temporary.string());
  ASSERT_TRUE(report.started());
  ASSERT_TRUE(report.WaitForFile(dir / "run" / "trajectories.png", 20));
  SignalMidRun(report, GetParam(), dir / "run" / "report.html");
  EXPECT_EQ(ExitCode(report.Wait()), 130);
  EXPECT_FALSE(fs::exists(dir / "run" / "report.html"));
  EXPECT_FALSE(fs::exists(dir / "run" / "report.html.tmp"));
  EXPECT_TRUE(fs::is_empty(temporary));
}

TEST_P(StopSignal, EndsARunWithFramesWithItsSummaryAndWholeFrames) {
  const fs::path out = testing::FreshTempDirectory("fault_frames_" + std::to_string(GetParam()));
  BackgroundFormation run({"run", kScenes + "paper_square_limited.yaml", "--backend", "bullet",
                           "-q", "--out", out.string(), "--frames", (out / "frames").string(),
                           "--size", "160x90"});
  ASSERT_TRUE(run.started());
  ASSERT_TRUE(run.WaitForFile(out / "frames" / "frame_00010.png", 1));
  SignalMidRun(run, GetParam(), out / "summary.json");
  EXPECT_EQ(ExitCode(run.Wait()), 130);
  EXPECT_NE(ReadFile(out / "summary.json").find("\"status\": \"interrupted\""), std::string::npos);
  EXPECT_GT(ExpectWholeFrames(out / "frames"), 10);
  ExpectWholeRows(out / "trajectory.csv");
}

TEST_P(StopSignal, EndsACompareWithBothSummariesAndTheComparisonSoFar) {
  const fs::path out = testing::FreshTempDirectory("fault_compare_" + std::to_string(GetParam()));
  BackgroundFormation compare(
      {"compare", kScenes + "paper_square_limited.yaml", "-q", "--out", out.string()});
  ASSERT_TRUE(compare.started());
  ASSERT_TRUE(compare.WaitForFile(out / "bullet" / "trajectory.csv", kUnderWay));
  SignalMidRun(compare, GetParam(), out / "bullet" / "summary.json");
  EXPECT_EQ(ExitCode(compare.Wait()), 130);
  EXPECT_NE(ReadFile(out / "ideal" / "summary.json").find("\"status\": \"ok\""), std::string::npos);
  EXPECT_NE(ReadFile(out / "bullet" / "summary.json").find("\"status\": \"interrupted\""),
            std::string::npos);
  const std::string comparison = ReadFile(out / "comparison.json");
  EXPECT_NE(comparison.find("\"bullet\": \"interrupted\""), std::string::npos) << comparison;
  EXPECT_LT(ExpectWholeRows(out / "bullet" / "trajectory.csv"), kFullLogRows);
}

std::string SignalName(const ::testing::TestParamInfo<int>& signal) {
  return signal.param == SIGINT ? "Sigint" : signal.param == SIGTERM ? "Sigterm" : "Sighup";
}

INSTANTIATE_TEST_SUITE_P(Signals, StopSignal, ::testing::Values(SIGINT, SIGTERM, SIGHUP),
                         SignalName);

TEST(Fault, ASecondSignalEndsTheProcessAtOnce) {
  const fs::path out = testing::FreshTempDirectory("fault_second_signal");
  BackgroundFormation run({"run", kScenes + "paper_square_limited.yaml", "--backend", "bullet",
                           "-q", "--out", out.string()});
  ASSERT_TRUE(run.started());
  ASSERT_TRUE(run.WaitForFile(out / "trajectory.csv", kUnderWay));
  // Stopped, the process holds both signals pending and takes them one after the other (in
  // the kernel's order) before its step loop could see the first.
  run.Signal(SIGSTOP);
  run.Signal(SIGINT);
  run.Signal(SIGTERM);
  run.Signal(SIGCONT);
  const int status = run.Wait();
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit code " << ExitCode(status);
  EXPECT_TRUE(WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM) << WTERMSIG(status);
}

TEST(Fault, AControlPeriodTooLongForTheLagsEndsUnstableWithTheLogSoFar) {
  // λv = λθ = 10 1/s sampled every 0.5 s: each RK4 step multiplies the lag error by ~-2.
  const fs::path out = testing::FreshTempDirectory("fault_coarse_dt");
  const testing::CommandResult result = testing::RunFormation(
      "run " + kScenes + "paper_square.yaml --dt 0.5 --log-every 0.5 -q --out " + out.string());
  EXPECT_EQ(result.exit_code, 3) << result.output;
  EXPECT_NE(result.output.find("unstable; last finite state at t = "), std::string::npos)
      << result.output;
  const std::string summary = ReadFile(out / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"unstable\""), std::string::npos) << summary;
  EXPECT_NE(summary.find(": robot "), std::string::npos) << summary;
  EXPECT_NE(summary.find("(diverged beyond 1e6)"), std::string::npos) << summary;
  const long rows = ExpectWholeRows(out / "trajectory.csv");
  EXPECT_GT(rows, 1 + 4);        // the finite states before it went
  EXPECT_LT(rows, 1 + 4 * 121);  // and not the 60 s it was asked for
}

TEST(Fault, ALogThatStopsFittingEndsTheRunOnAWholeRow) {
  // A file size limit makes the log fail part-way exactly as a filling disk does (EFBIG
  // instead of ENOSPC), without needing a small file system.
  const fs::path out = testing::FreshTempDirectory("fault_file_size_limit");
  BackgroundFormation run({"run", kScenes + "paper_square.yaml", "-q", "--out", out.string()},
                          "ulimit -f 400;");  // blocks of 512 (dash) or 1024 bytes (bash)
  ASSERT_TRUE(run.started());
  EXPECT_EQ(ExitCode(run.Wait()), 4);
  const std::string summary = ReadFile(out / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"write_failed\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("trajectory.csv: write failed: File too large"), std::string::npos)
      << summary;
  EXPECT_LE(fs::file_size(out / "trajectory.csv"), 400u * 1024u);
  const long rows = ExpectWholeRows(out / "trajectory.csv");
  EXPECT_GT(rows, 100);
  EXPECT_LT(rows, kFullLogRows);
}

TEST(Fault, AFrameThatDoesNotFitIsReportedAndNotLeftHalfWritten) {
  const fs::path dir = testing::FreshTempDirectory("fault_frame_size_limit");
  ASSERT_EQ(testing::RunFormation("run " + kScenes + "paper_square.yaml -q --duration 1 --out " +
                                  (dir / "run").string())
                .exit_code,
            0);
  BackgroundFormation render({"render", (dir / "run").string(), "--out", (dir / "frames").string()},
                             "ulimit -f 8;");  // 4 KiB: no 1280x720 frame fits
  ASSERT_TRUE(render.started());
  EXPECT_EQ(ExitCode(render.Wait()), 4);
  EXPECT_EQ(ExpectWholeFrames(dir / "frames"), 0);
}

TEST(Fault, ValidateEndsAtOnceOnSigterm) {
  // validate writes nothing, so a signal ends it at once instead of being noted for later: a
  // 50 000-follower scene takes it ~2 s, long enough to be signalled while it works.
  const fs::path dir = testing::FreshTempDirectory("fault_validate_sigterm");
  fs::create_directories(dir);
  {
    std::ofstream scene(dir / "big.yaml");
    scene << "name: big\ntime: {duration: 1.0, dt: 0.01, log_every: 0.01}\n"
             "leader: {name: l, start: {x: 0, y: 0}, path: {x: \"t\", y: \"0\"}}\nfollowers:\n";
    for (int i = 0; i < 50000; ++i) {
      scene << "  - {name: f" << i << ", distance: " << 1 + i % 200
            << ", angle: 0, start: {x: " << -1 - i % 200 << ", y: " << i / 200 << "}}\n";
    }
  }
  testing::BackgroundFormation validate({"validate", (dir / "big.yaml").string()});
  ASSERT_TRUE(validate.started());
  // Signal once the shell has become formation (the exec is done), never the shell itself.
  bool running = false;
  for (int k = 0; k < 2000 && !running; ++k) {
    std::error_code error;
    const fs::path exe =
        fs::read_symlink("/proc/" + std::to_string(validate.pid()) + "/exe", error);
    running = !error && exe.filename() == "formation";
    if (!running) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(running);
  // Well into the parse (> 1 s in all), past where run/compare/render install their handlers.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  validate.Signal(SIGTERM);
  const int status = validate.Wait();
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit status " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
}

}  // namespace
}  // namespace formation
