// What the report's 3-D replay is given (render/replay_scene.h): base64 that decodes, meshes
// decimated to their budget, runs thinned to theirs with the last sample kept, and the same
// numbers back.

#include "render/replay_scene.h"

#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/model_cache.h"
#include "scene/scene_loader.h"

namespace formation {
namespace {

Scene TwoRobots() {
  return ParseScene(R"yaml(
name: replay-test
time: {duration: 10.0, dt: 0.01, log_every: 0.01}
leader: {name: a, start: {x: 0, y: 0, v: 0, theta: 0}, path: {x: "t", y: "0"}}
followers:
  - {name: b, distance: 3, angle: 0, start: {x: -3, y: 0, v: 0, theta: 0}}
world: {obstacles: [{box: {center: [5, 2], size: [1, 2, 0.5], yaw: 0}}]}
)yaml",
                    "replay.yaml");
}

std::vector<unsigned char> FromBase64(const std::string& text) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<unsigned char> out;
  unsigned bits = 0;
  int count = 0;
  for (const char c : text) {
    if (c == '=') break;
    bits = (bits << 6) | static_cast<unsigned>(alphabet.find(c));
    count += 6;
    if (count >= 8) {
      count -= 8;
      out.push_back(static_cast<unsigned char>((bits >> count) & 0xff));
    }
  }
  return out;
}

// The float32 array of JSON field `key` after `from` (the first one there).
std::vector<float> FloatsOf(const std::string& json, const std::string& key, size_t from = 0) {
  const std::string marker = "\"" + key + "\":\"";
  const size_t at = json.find(marker, from);
  EXPECT_NE(at, std::string::npos) << key;
  if (at == std::string::npos) return {};
  const size_t begin = at + marker.size();
  const std::vector<unsigned char> bytes =
      FromBase64(json.substr(begin, json.find('"', begin) - begin));
  std::vector<float> values(bytes.size() / 4);
  std::memcpy(values.data(), bytes.data(), values.size() * 4);
  return values;
}

ReplayRun Straight(const std::string& name, int samples, double speed) {
  ReplayRun run{name, name, 1.0f, 0.0f, {}};
  for (int k = 0; k < samples; ++k) {
    const double t = 0.01 * k;
    run.samples.push_back({t,
                           {{speed * t, 0.0, 0.1, speed * t, 0.0},
                            {speed * t - 3.0, 0.5, -0.2, speed * t - 3.0, 0.0}}});
  }
  return run;
}

TEST(Base64, EncodesTheStandardsExamples) {
  const std::pair<const char*, const char*> examples[] = {{"", ""},
                                                          {"f", "Zg=="},
                                                          {"fo", "Zm8="},
                                                          {"foo", "Zm9v"},
                                                          {"foob", "Zm9vYg=="},
                                                          {"fooba", "Zm9vYmE="},
                                                          {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, encoded] : examples) {
    EXPECT_EQ(Base64(plain, std::strlen(plain)), encoded) << plain;
  }
}

TEST(DecimatedMesh, KeepsASmallMeshAndShrinksALargeOneToItsBudget) {
  const Mesh small = BoxMesh(1, 2, 3);
  EXPECT_EQ(DecimatedMesh(small, 100).indices, small.indices);
  const Mesh sphere = SphereMesh(0.5f, 96);
  ASSERT_GT(sphere.triangle_count(), 5000);
  const Mesh fewer = DecimatedMesh(sphere, 1000);
  EXPECT_LE(fewer.triangle_count(), 1000);
  EXPECT_GT(fewer.triangle_count(), 100);  // still a sphere, not a box
  // Its outline: every vertex within a cell of the sphere's surface.
  for (size_t i = 0; i < fewer.positions.size(); i += 3) {
    const double r = std::sqrt(fewer.positions[i] * fewer.positions[i] +
                               fewer.positions[i + 1] * fewer.positions[i + 1] +
                               fewer.positions[i + 2] * fewer.positions[i + 2]);
    EXPECT_NEAR(r, 0.5, 0.1) << i;
  }
  for (const std::uint32_t index : fewer.indices) {
    EXPECT_LT(index, static_cast<std::uint32_t>(fewer.vertex_count()));
  }
}

TEST(ReplayJson, HoldsEachRunsPosesThinnedToTheBudgetWithTheLastSampleKept) {
  const Scene scene = TwoRobots();
  const std::vector<SharedRobotModel> models = SceneRobotModels(scene);
  ReplayBudget budget;
  budget.robot_samples = 1001;  // 2 runs x 2 robots x 1001 samples: every 4th
  const std::string json = ReplayJson(
      scene, models, {Straight("bullet", 1001, 1.0), Straight("ideal", 1001, 0.5)}, budget);
  EXPECT_NE(json.find("\"stride\":4,"), std::string::npos);
  const size_t second = json.find("\"name\":\"ideal\"");
  ASSERT_NE(second, std::string::npos);
  const std::vector<float> t = FloatsOf(json, "t", json.find("\"runs\""));
  ASSERT_EQ(t.size(), 251u);  // 0, 4, ..., 1000
  EXPECT_FLOAT_EQ(t[1], 0.04f);
  EXPECT_FLOAT_EQ(t.back(), 10.0f);
  const std::vector<float> pose = FloatsOf(json, "pose", json.find("\"runs\""));
  ASSERT_EQ(pose.size(), 251u * 2 * 3);
  EXPECT_FLOAT_EQ(pose[6 * 250], 10.0f);      // a at t = 10 s
  EXPECT_FLOAT_EQ(pose[6 * 250 + 3], 7.0f);   // b, 3 m behind
  EXPECT_FLOAT_EQ(pose[6 * 250 + 5], -0.2f);  // b's heading
  const std::vector<float> ref = FloatsOf(json, "ref", json.find("\"runs\""));
  EXPECT_EQ(ref.size(), 251u * 2 * 2);  // the solid run's desired positions
  // The second run: its own poses, and no desired positions.
  const std::vector<float> ghost = FloatsOf(json, "pose", second);
  ASSERT_EQ(ghost.size(), pose.size());
  EXPECT_FLOAT_EQ(ghost[6 * 250], 5.0f);
  const size_t next_run = json.find("\"pose\"", second);
  EXPECT_EQ(json.find("\"ref\"", second), std::string::npos)
      << json.substr(second, next_run - second);
  // The scene: robots with their models and who they follow, the obstacle, the path.
  EXPECT_NE(json.find("\"name\":\"b\",\"model\":0,\"follows\":0,"), std::string::npos);
  EXPECT_NE(json.find("\"shape\":\"box\",\"x\":5,\"y\":2,\"yaw\":0,\"size_x\":1,\"size_y\":2,"),
            std::string::npos);
  const std::vector<float> path = FloatsOf(json, "path");
  ASSERT_EQ(path.size(), 2u * 201);  // every 0.05 s of 10 s
  EXPECT_FLOAT_EQ(path[2 * 200], 10.0f);
}

TEST(ReplayJson, EveryLoggedSampleWhenTheyFit) {
  const Scene scene = TwoRobots();
  const std::string json = ReplayJson(scene, SceneRobotModels(scene), {Straight("ideal", 7, 1.0)});
  EXPECT_NE(json.find("\"stride\":1,"), std::string::npos);
  EXPECT_EQ(FloatsOf(json, "t", json.find("\"runs\"")).size(), 7u);
  EXPECT_NE(json.find("\"logged_samples\":7,"), std::string::npos);
}

TEST(ReplayJson, RefusesRunsOfAnotherFormation) {
  const Scene scene = TwoRobots();
  ReplayRun wrong = Straight("ideal", 3, 1.0);
  wrong.samples[1].robots.pop_back();
  EXPECT_THROW(ReplayJson(scene, SceneRobotModels(scene), {wrong}), std::invalid_argument);
}

}  // namespace
}  // namespace formation
