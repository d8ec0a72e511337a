// The run API: what RunScene and CompareScene write, return and refuse.

#include "run/run_scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "run/backends.h"
#include "scene/scene_loader.h"
#include "test_scenes.h"
#include "test_util.h"

namespace formation {
namespace {
namespace fs = std::filesystem;
using testing::FreshTempDirectory;
using testing::ReadFile;

Scene ShortPaperScene(double duration = 2.0) {
  Scene scene = ParseScene(testing::kPaperSquareYaml, "paper.yaml");
  TimeConfig time = scene.time;
  time.duration = duration;
  OverrideTime(time, "test", &scene);
  return scene;
}

TEST(RunScene, InMemoryGivesTheSameSummaryAsARunOnDisk) {
  const Scene scene = ShortPaperScene();
  RecordingSink record;
  RunRequest in_memory;
  in_memory.scene = &scene;
  in_memory.sinks = {&record};
  const RunResult memory = RunScene(in_memory);
  ASSERT_EQ(memory.summary.status, RunStatus::kOk) << memory.summary.message;
  EXPECT_EQ(record.t.size(), 201u);  // 2 s logged every 0.01 s, both ends

  const fs::path dir = FreshTempDirectory("run_api_disk");
  RunRequest on_disk;
  on_disk.scene = &scene;
  on_disk.out_dir = dir.string();
  const RunResult disk = RunScene(on_disk);
  ASSERT_EQ(disk.summary.status, RunStatus::kOk) << disk.summary.message;
  EXPECT_EQ(ReadFile(dir / "summary.json"), SummaryJson(memory.summary));
  EXPECT_TRUE(fs::exists(dir / "trajectory.csv"));
  EXPECT_TRUE(fs::exists(dir / "scene.yaml"));
  EXPECT_FALSE(fs::exists(dir / "tracker.csv"));
}

TEST(RunScene, SummaryOutputsWriteNoLogs) {
  const Scene scene = ShortPaperScene();
  const fs::path dir = FreshTempDirectory("run_api_summary_only");
  RunRequest request;
  request.scene = &scene;
  request.out_dir = dir.string();
  request.outputs = RunOutputs::kSummary;
  ASSERT_EQ(RunScene(request).summary.status, RunStatus::kOk);
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_TRUE(fs::exists(dir / "scene.yaml"));
  EXPECT_FALSE(fs::exists(dir / "trajectory.csv"));
}

TEST(RunScene, EachBackendWritesItsOwnLogsAndNoStaleOnesStay) {
  const Scene scene = ShortPaperScene(0.5);
  const fs::path dir = FreshTempDirectory("run_api_backend_logs");
  RunRequest request;
  request.scene = &scene;
  request.out_dir = dir.string();
  request.backend = "bullet";
  ASSERT_EQ(RunScene(request).summary.status, RunStatus::kOk);
  EXPECT_TRUE(fs::exists(dir / "tracker.csv"));
  request.backend = "ideal";
  request.overwrite = true;
  ASSERT_EQ(RunScene(request).summary.status, RunStatus::kOk);
  EXPECT_FALSE(fs::exists(dir / "tracker.csv"));
  EXPECT_NE(ReadFile(dir / "summary.json").find("\"backend\": \"ideal\""), std::string::npos);
}

TEST(RunScene, RefusesAnExistingRunWithoutOverwrite) {
  const Scene scene = ShortPaperScene(0.5);
  const fs::path dir = FreshTempDirectory("run_api_refuse");
  RunRequest request;
  request.scene = &scene;
  request.out_dir = dir.string();
  ASSERT_EQ(RunScene(request).summary.status, RunStatus::kOk);
  const std::string before = ReadFile(dir / "trajectory.csv");
  try {
    RunScene(request);
    ADD_FAILURE() << "a second run into the same directory was not refused";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("--force"), std::string::npos) << error.what();
  }
  EXPECT_EQ(ReadFile(dir / "trajectory.csv"), before);
}

TEST(RunScene, AnUnknownBackendIsBadInputNamingTheOnesThereAre) {
  const Scene scene = ShortPaperScene(0.5);
  RunRequest request;
  request.scene = &scene;
  request.backend = "chrono";
  try {
    RunScene(request);
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("ideal, bullet, ode, mujoco"), std::string::npos) << error.what();
  }
}

TEST(RunScene, ADirectoryThatCannotBeMadeIsAWriteFailureNotBadInput) {
  const Scene scene = ShortPaperScene(0.5);
  const fs::path dir = FreshTempDirectory("run_api_blocked");
  fs::create_directories(dir);
  std::ofstream(dir / "file") << "a file where a directory should go";
  RunRequest request;
  request.scene = &scene;
  request.out_dir = (dir / "file" / "run").string();
  const RunResult result = RunScene(request);
  EXPECT_EQ(result.summary.status, RunStatus::kWriteFailed);
  EXPECT_NE(result.summary.message.find("cannot create"), std::string::npos)
      << result.summary.message;
}

TEST(CompareScene, InMemoryComparesBothBackends) {
  const Scene scene = ShortPaperScene(1.0);
  CompareRequest request;
  request.scene = &scene;
  const CompareResult result = CompareScene(request);
  ASSERT_EQ(result.status, RunStatus::kOk) << result.message;
  EXPECT_EQ(result.runs[0].summary.backend, "ideal");
  EXPECT_EQ(result.runs[1].summary.backend, "bullet");
  EXPECT_EQ(result.comparisons[0].robots.size(), 4u);
  EXPECT_EQ(result.comparisons[0].samples, 101);
  // Physics starts where the ideal model starts and then departs from it.
  EXPECT_GT(result.comparisons[0].robots[0].max_position, 0.0);
}

// Four backends: each compared against the first, and the engines' verdict. A gentle
// formation (a leader at 0.5 m/s, followers starting in their slots) departs from the ideal
// model in no kind under any of the three engines: no sentence, but the engines' distance from
// each other.
TEST(CompareScene, FourBackendsCompareEachWithTheFirstAndTheEnginesWithEachOther) {
  const Scene scene = ParseScene(R"yaml(
name: gentle
time: {duration: 4.0, dt: 0.001, log_every: 0.01}
controller: {v_max: 1.0, omega_max: 3.0, low_speed: hysteresis}
leader: {name: l, start: {x: 0, y: 0, v: 0.5, theta: 0}, path: {x: "0.5*t", y: "0.2*sin(0.3*t)"}}
followers:
  - {name: a, distance: 1.5, angle: 0.6, start: {x: -1.24, y: -0.85, v: 0.5, theta: 0}}
  - {name: b, distance: 1.5, angle: -0.6, start: {x: -1.24, y: 0.85, v: 0.5, theta: 0}}
)yaml",
                                 "gentle.yaml");
  const fs::path dir = FreshTempDirectory("compare_three");
  CompareRequest request;
  request.scene = &scene;
  request.backends = {"ideal", "bullet", "ode", "mujoco"};
  request.out_dir = (dir / "cmp").string();
  const CompareResult result = CompareScene(request);
  ASSERT_EQ(result.status, RunStatus::kOk) << result.message;
  ASSERT_EQ(result.runs.size(), 4u);
  ASSERT_EQ(result.comparisons.size(), 3u);
  EXPECT_EQ(result.runs[2].summary.backend, "ode");
  EXPECT_EQ(result.runs[3].summary.backend, "mujoco");
  EXPECT_EQ(result.engines.engines, (std::vector<std::string>{"bullet", "ode", "mujoco"}));
  for (const Comparison& comparison : result.comparisons) {
    EXPECT_TRUE(comparison.kinds.empty()) << comparison.differences[0];
  }
  EXPECT_TRUE(result.engines.sentences.empty()) << result.engines.sentences[0];
  ASSERT_EQ(result.engines.between.size(), 2u);
  // The engines drive the same robot: close, but not the same bytes.
  for (const Comparison& between : result.engines.between) {
    for (const RobotDeviation& d : between.robots) {
      EXPECT_GT(d.max_position, 0.0) << d.name;
      EXPECT_LT(d.max_position, 0.05) << d.name;
    }
  }
  for (const char* file :
       {"ideal/trajectory.csv", "bullet/trajectory.csv", "ode/tracker.csv", "mujoco/tracker.csv",
        "comparison.json", "comparison.csv", "comparison_ode.json", "comparison_ode.csv",
        "comparison_mujoco.json", "engines.json"}) {
    EXPECT_TRUE(fs::exists(dir / "cmp" / file)) << file;
  }
  std::ifstream in(dir / "cmp" / "comparison_ode.json");
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(json.find("\"first\": \"ideal\", \"second\": \"ode\""), std::string::npos) << json;
}

// The three engines' verdict on the first 10 s of the limited paper scene (each engine's run
// of it is a golden: tests/golden/): one departure all three show, which is the physics', and
// departures that only some engines show, named. Each engine's own start differs (the start
// under `low_speed: paper` is chaotic), so a change to any engine's physics moves these. One
// departure all three show, one two show, one MuJoCo alone shows.
TEST(CompareScene, ThreeEnginesSayWhatAllShowAndWhatOneAloneShows) {
  Scene scene = LoadSceneFile(FORMATION_SOURCE_DIR "/scenes/paper_square_limited.yaml");
  TimeConfig time = scene.time;
  time.duration = 10.0;
  OverrideTime(time, "test", &scene);
  CompareRequest request;
  request.scene = &scene;
  request.backends = {"ideal", "bullet", "ode", "mujoco"};
  const CompareResult result = CompareScene(request);
  ASSERT_EQ(result.status, RunStatus::kOk) << result.message;
  const std::vector<std::string>& said = result.engines.sentences;
  const auto says = [&said](const std::string& sentence) {
    return std::find(said.begin(), said.end(), sentence) != said.end();
  };
  EXPECT_TRUE(says("f1's wheel motors saturate under bullet, ode and mujoco: a departure of the "
                   "physics, not of one engine."))
      << ::testing::PrintToString(said);
  EXPECT_TRUE(says("f2 reverses under bullet and mujoco but not under ode: this departure "
                   "depends on the engine."))
      << ::testing::PrintToString(said);
  EXPECT_TRUE(says("f1 ends on another side of leader under mujoco but not under bullet and ode: "
                   "this departure depends on the engine."))
      << ::testing::PrintToString(said);
  EXPECT_EQ(result.engines.engine_dependent, static_cast<long>(said.size()) - 1);
}

TEST(CompareScene, ABackendsListOfOneOrWithARepeatIsRefusedBeforeAnyRun) {
  const Scene scene = ShortPaperScene(1.0);
  for (const std::vector<std::string>& backends :
       {std::vector<std::string>{"bullet"}, {"ideal", "ideal"}, {"ideal", "chrono"}}) {
    CompareRequest request;
    request.scene = &scene;
    request.backends = backends;
    EXPECT_THROW(CompareScene(request), InputError) << backends.back();
  }
}

TEST(Backends, TheTableNamesEachBackendOnce) {
  EXPECT_EQ(BackendNames(), "ideal, bullet, ode, mujoco");
  for (const char* physics : {"bullet", "ode", "mujoco"}) {
    EXPECT_EQ(FindBackend(physics, "test").log_files, std::vector<std::string>{"tracker.csv"});
  }
}

}  // namespace
}  // namespace formation

namespace formation {
namespace {

// A formation large enough to be split over threads: 1200 followers of the leader, 1300 that
// follow those (a second level), some with a shape that changes, some reversing (hysteresis),
// and a disturbance per robot for a few.
std::string LargeFormationYaml() {
  std::string yaml =
      "name: large\ntime: {duration: 0.5, dt: 0.001, log_every: 0.05}\n"
      "controller: {v_max: 3.0, omega_max: 20.0}\n"
      "disturbance: {v: \"sin(t)\", theta: \"cos(2*t)\"}\n"
      "leader: {name: leader, start: {x: 0, y: 0, v: 0.5, theta: 0.78}, path: {x: \"-5*sin(t/5)\","
      " y: \"t/5\"}}\nfollowers:\n";
  for (int i = 0; i < 2500; ++i) {
    const bool second = i >= 1200;
    const double distance = 1.0 + 0.01 * (i % 97);
    const double angle = -1.5 + 3.0 * (i % 31) / 30.0;
    yaml += "  - {name: f" + std::to_string(i) +
            ", follows: " + (second ? "f" + std::to_string(i - 1200) : std::string("leader")) +
            ", distance: " +
            (i % 211 == 0 ? "\"" + std::to_string(distance) + " + 0.2*sin(t)\""
                          : std::to_string(distance)) +
            ", angle: " + std::to_string(angle) + ", start: {x: " + std::to_string(0.3 * (i % 50)) +
            ", y: " + std::to_string(0.3 * (i / 50)) + ", v: " + (i % 7 == 0 ? "-0.2" : "0.3") +
            ", theta: " + std::to_string(0.1 * (i % 60)) + "}" +
            (i % 5 == 0 ? ", controller: {low_speed: hysteresis}" : "") +
            (i % 301 == 0 ? ", disturbance: {v: \"0.5*sin(3*t)\", theta: \"0\"}" : "") + "}\n";
  }
  return yaml;
}

// `scene` run into a fresh directory named after `name` on `threads` threads.
RunResult RunOnThreads(const Scene& scene, const std::string& name, int threads, fs::path* dir) {
  *dir = FreshTempDirectory(name + "_" + std::to_string(threads));
  RunRequest request;
  request.scene = &scene;
  request.out_dir = dir->string();
  request.threads = threads;
  return RunScene(request);
}

TEST(RunScene, ALargeFormationDivergesTheSameWayOnAnyNumberOfThreads) {
  std::string yaml = LargeFormationYaml();
  const std::string time = "{duration: 0.5, dt: 0.001, log_every: 0.05}";
  yaml.replace(yaml.find(time), time.size(), "{duration: 20, dt: 0.05, log_every: 0.05}");
  // A disturbance that grows without bound drives every robot's speed past 1e6 m/s.
  const std::string bounded = "{v: \"sin(t)\"";
  yaml.replace(yaml.find(bounded), bounded.size(), "{v: \"exp(t)\"");
  const Scene scene = ParseScene(yaml, "large.yaml");
  std::string summary;
  for (int threads : {1, 2}) {
    fs::path dir;
    const RunResult result = RunOnThreads(scene, "run_threads_unstable", threads, &dir);
    ASSERT_EQ(result.summary.status, RunStatus::kUnstable) << result.summary.message;
    if (threads == 1) {
      summary = ReadFile(dir / "summary.json");
      EXPECT_NE(summary.find("unstable at t = "), std::string::npos) << summary.substr(0, 400);
    } else {
      EXPECT_EQ(ReadFile(dir / "summary.json"), summary);
    }
  }
}

TEST(RunScene, ALargeFormationGivesTheSameBytesOnAnyNumberOfThreads) {
  const Scene scene = ParseScene(LargeFormationYaml(), "large.yaml");
  ASSERT_EQ(scene.robots.size(), 2501u);
  std::string trajectory, summary;
  for (int threads : {1, 2, 3, 4}) {
    fs::path dir;
    const RunResult result = RunOnThreads(scene, "run_threads", threads, &dir);
    ASSERT_EQ(result.summary.status, RunStatus::kOk) << result.summary.message;
    EXPECT_EQ(result.summary.threads, threads);
    if (threads == 1) {
      trajectory = ReadFile(dir / "trajectory.csv");
      summary = ReadFile(dir / "summary.json");
      ASSERT_GT(trajectory.size(), 1000000u);
      continue;
    }
    EXPECT_TRUE(ReadFile(dir / "trajectory.csv") == trajectory) << threads << " threads";
    EXPECT_EQ(ReadFile(dir / "summary.json"), summary) << threads << " threads";
  }
}

}  // namespace
}  // namespace formation
