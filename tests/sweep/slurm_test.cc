// The Slurm path of `formation sweep` on a real single-node cluster (tools/slurm_local.sh):
// needs root (slurmd); without it the test is skipped, and fails under CI=true.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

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

// Runs `command` through the shell; its output, and its exit status in *status.
std::string Shell(const std::string& command, int* status) {
  std::FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::string output;
  char buffer[4096];
  while (size_t n = std::fread(buffer, 1, sizeof(buffer), pipe)) output.append(buffer, n);
  const int raw = pclose(pipe);
  *status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return output;
}

// The log of a submitted sweep's collect job once it says it is done, polled for (no fixed
// sleeps) for up to 3 minutes.
std::string CollectLog(const fs::path& sweep_dir) {
  const fs::path collect_log = sweep_dir / "slurm" / "collect.out";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(180);
  while (
      std::chrono::steady_clock::now() < deadline &&
      (!fs::exists(collect_log) || ReadFile(collect_log).find("collected") == std::string::npos)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return fs::exists(collect_log) ? ReadFile(collect_log) : "(no collect.out)";
}

// A real single-node Slurm (tools/slurm_local.sh), started for the test and stopped after it.
class LocalSlurm : public ::testing::Test {
 protected:
  void SetUp() override {
    if (geteuid() != 0) {
      const char* ci = std::getenv("CI");
      if (ci != nullptr && std::string(ci) == "true") {
        FAIL() << "CI=true but not root: the Slurm round trip cannot run";
      }
      GTEST_SKIP() << "slurmd needs root";
    }
    state_ = testing::FreshTempDirectory("slurm_state");
    environment_ = "FORMATION_SLURM_DIR=" + state_.string();
    int status = 0;
    const std::string output = Shell(environment_ + " " + Tool() + " start", &status);
    ASSERT_EQ(status, 0) << output;
    const size_t at = output.find("export SLURM_CONF=");
    ASSERT_NE(at, std::string::npos) << output;
    const std::string conf = output.substr(at + 18, output.find('\n', at) - at - 18);
    environment_ += " SLURM_CONF=" + conf;
    started_ = true;
  }
  void TearDown() override {
    if (!started_) return;
    int status = 0;
    const std::string output = Shell(environment_ + " " + Tool() + " stop", &status);
    EXPECT_EQ(status, 0) << output;
  }
  static std::string Tool() { return std::string(FORMATION_SOURCE_DIR) + "/tools/slurm_local.sh"; }

  // The sweep `file` run here on 2 jobs into local/ beside it, and submitted to Slurm in
  // `shards` array tasks into cluster/: sbatch's submission, and the collect job's log.
  struct BothWays {
    fs::path local, cluster;
    testing::CommandResult submitted;
    std::string log;
  };
  BothWays SweepHereAndOnSlurm(const fs::path& file, int shards) const {
    BothWays runs;
    runs.local = file.parent_path() / "local";
    runs.cluster = file.parent_path() / "cluster";
    EXPECT_EQ(RunFormation("sweep " + file.string() + " -q --jobs 2 --out " + runs.local.string())
                  .exit_code,
              0);
    runs.submitted = RunFormation("sweep " + file.string() + " --slurm --shards " +
                                      std::to_string(shards) + " --out " + runs.cluster.string(),
                                  environment_);
    EXPECT_EQ(runs.submitted.exit_code, 0) << runs.submitted.output;
    runs.log = CollectLog(runs.cluster);
    return runs;
  }

  fs::path state_;
  std::string environment_;
  bool started_ = false;
};

TEST_F(LocalSlurm, ASweepThroughSlurmGivesTheSameTablesAsALocalRun) {
  const auto [local, cluster, submitted, log] =
      SweepHereAndOnSlurm(WriteSweep("slurm", kSmallSweep), 3);
  ASSERT_EQ(submitted.exit_code, 0) << submitted.output;
  EXPECT_NE(submitted.output.find("submitted job array"), std::string::npos) << submitted.output;
  ASSERT_NE(log.find("20 of 20 cases collected (0 missing, 0 failed)"), std::string::npos) << log;
  for (int shard = 0; shard < 3; ++shard) {
    EXPECT_TRUE(fs::exists(cluster / "slurm" / ("shard-" + std::to_string(shard) + ".out")));
  }
  EXPECT_EQ(ReadFile(cluster / "results.csv"), ReadFile(local / "results.csv"));
  EXPECT_EQ(ReadFile(cluster / "points.csv"), ReadFile(local / "points.csv"));
  EXPECT_NE(ReadFile(cluster / "slurm" / "sweep.sbatch").find("#SBATCH --array=0-2\n"),
            std::string::npos);
}

// The three engines beside the ideal model, through Slurm: the tables a local run gives.
TEST_F(LocalSlurm, ASweepOnTheThreeEnginesGivesTheLocalTables) {
  const auto [local, cluster, submitted, log] =
      SweepHereAndOnSlurm(WriteSweep("slurm_engines",
                                     "backends: [ideal, bullet, ode, mujoco]\n"
                                     "set: {time.duration: 1}\n"
                                     "grid:\n  controller.k: [1, 4]\n"),
                          2);
  ASSERT_EQ(submitted.exit_code, 0) << submitted.output;
  ASSERT_NE(log.find("2 of 2 cases collected (0 missing, 0 failed)"), std::string::npos) << log;
  const std::string results = ReadFile(cluster / "results.csv");
  EXPECT_EQ(results, ReadFile(local / "results.csv"));
  for (const char* row : {",mujoco,", ",compare_mujoco,", ",compare_ode,"}) {
    EXPECT_NE(results.find(row), std::string::npos) << row << "\n" << results;
  }
}

TEST_F(LocalSlurm, ATaskLoadsThePluginLawTheSweepWasGiven) {
  // Two shards, one case each: the built-in kanayama and the plug-in written again from the
  // SDK; the array's tasks and the collect job load the plug-in from the scripts' --plugin.
  const fs::path dir = testing::FreshTempDirectory("sweep_slurm_plugin");
  fs::create_directories(dir);
  const fs::path file = dir / "laws.yaml";
  std::ofstream(file) << "scene: " << FORMATION_SOURCE_DIR << "/scenes/baseline_square.yaml\n"
                      << "set: {time.duration: 2}\n"
                      << "grid:\n  controller.law: [kanayama, kanayama_plugin]\n";
  const fs::path cluster = file.parent_path() / "cluster";
  const auto submitted =
      RunFormation("sweep " + file.string() + " --slurm --shards 2 --out " + cluster.string() +
                       " --plugin " + FORMATION_KANAYAMA_PLUGIN,
                   environment_);
  ASSERT_EQ(submitted.exit_code, 0) << submitted.output;
  const std::string log = CollectLog(cluster);
  ASSERT_NE(log.find("2 of 2 cases collected (0 missing, 0 failed)"), std::string::npos) << log;
  const std::string results = ReadFile(cluster / "results.csv");
  const size_t first = results.find("\n0,ideal,kanayama,kanayama,ok,");
  const size_t second = results.find("\n1,ideal,kanayama_plugin,kanayama_plugin,ok,");
  ASSERT_NE(first, std::string::npos) << results;
  ASSERT_NE(second, std::string::npos) << results;
  // The same numbers after the law columns.
  const auto numbers = [&](size_t at) {
    const size_t ok = results.find(",ok,", at);
    return results.substr(ok, results.find('\n', ok) - ok);
  };
  EXPECT_EQ(numbers(first), numbers(second));
}

}  // namespace
}  // namespace formation
