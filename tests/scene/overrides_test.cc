// --set and a sweep's keys: key paths, how they change a scene, and their messages.

#include "scene/overrides.h"

#include <gtest/gtest.h>

#include "common/error.h"
#include "scene/scene_loader.h"
#include "test_scenes.h"

namespace formation {
namespace {

std::string ErrorOf(const std::vector<std::string>& sets) {
  std::vector<SceneOverride> overrides;
  try {
    for (const std::string& text : sets) overrides.push_back(ParseSetOption(text));
    ParseScene(testing::kPaperSquareYaml, "paper.yaml", overrides);
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no error)";
}

Scene WithSets(const std::vector<std::string>& sets) {
  std::vector<SceneOverride> overrides;
  for (const std::string& text : sets) overrides.push_back(ParseSetOption(text));
  return ParseScene(testing::kPaperSquareYaml, "paper.yaml", overrides);
}

TEST(KeyPath, ReadsKeysIndicesAndStars) {
  const std::vector<KeyPathPart> parts = ParseKeyPath("followers[*].start.v", "test");
  ASSERT_EQ(parts.size(), 4u);
  EXPECT_EQ(parts[0].key, "followers");
  EXPECT_FALSE(parts[1].is_key());
  EXPECT_EQ(parts[1].index, -1);
  EXPECT_EQ(parts[3].key, "v");
  EXPECT_EQ(KeyPathText(ParseKeyPath("followers[12].distance", "test")), "followers[12].distance");
  for (const char* bad : {"", ".k", "controller.", "controller..k", "[0].k", "followers[x]",
                          "followers[1", "followers[-1]", "a b", "k=1"}) {
    EXPECT_THROW(ParseKeyPath(bad, "test"), InputError) << bad;
  }
}

TEST(SetOption, ChangesTheSceneAsTheFileWould) {
  const Scene scene = WithSets({"controller.k=6", "followers[*].start.v=0",
                                "followers[1].distance=2", "disturbance.v=2*sin(t)"});
  for (const RobotSpec& robot : scene.robots) {
    EXPECT_EQ(robot.controller.param("k"), 6.0);
    EXPECT_EQ(robot.disturbance.v, "2*sin(t)");
  }
  EXPECT_EQ(scene.robots[0].start.v, 0.5);  // the leader is not a follower
  for (size_t i = 1; i < scene.robots.size(); ++i) EXPECT_EQ(scene.robots[i].start.v, 0.0);
  EXPECT_EQ(scene.robots[2].distance, 2.0);
  EXPECT_EQ(scene.overrides.size(), 4u);
  EXPECT_EQ(scene.overrides[0], "--set controller.k=6");
}

TEST(SetOption, ALaterOneWinsAndAMappingValueReplacesTheWholeEntry) {
  EXPECT_EQ(WithSets({"controller.k=6", "controller.k=7"}).robots[0].controller.param("k"), 7.0);
  const Scene scene = WithSets({"followers[0].start={x: 9, y: 8}"});
  EXPECT_EQ(scene.robots[1].start.x, 9.0);
  EXPECT_EQ(scene.robots[1].start.v, 0.0);  // the file's v went with the old mapping
}

TEST(SetOption, ChangesTheHashSoThatDifferentRunsAreToldApart) {
  EXPECT_NE(WithSets({"controller.k=6"}).source_hash, WithSets({}).source_hash);
  EXPECT_EQ(WithSets({"controller.k=6"}).source_hash, WithSets({"controller.k=6"}).source_hash);
}

TEST(SetOption, MessagesNameTheSetAndTheKeyPath) {
  EXPECT_EQ(ErrorOf({"controller.k=-1"}),
            "--set controller.k=-1: controller.k: = -1. Violated constraint: k in [0, 1e6] m/s²");
  EXPECT_NE(ErrorOf({"contrller.k=1"})
                .find("--set contrller.k=1: contrller: unknown key (did "
                      "you mean 'controller'?)"),
            std::string::npos);
  EXPECT_EQ(ErrorOf({"followers[7].distance=1"}),
            "--set followers[7].distance=1: followers[7] matches nothing: followers has 3 "
            "entries, [0] to [2]");
  EXPECT_EQ(ErrorOf({"name.x=1"}),
            "--set name.x=1: name.x matches nothing: name is the value \"paper-square\", not a "
            "mapping of keys");
  EXPECT_EQ(ErrorOf({"leader[*].x=1"}),
            "--set leader[*].x=1: leader[*] matches nothing: leader is a mapping, not a list");
  EXPECT_EQ(ErrorOf({"followers[1].start={x: 1}"}),
            "--set followers[1].start={x: 1}: followers[1].start: missing required key 'y'");
  EXPECT_EQ(ErrorOf({"controller.k"}),
            "--set \"controller.k\": expected KEY=VALUE, e.g. "
            "controller.k=6");
  EXPECT_NE(ErrorOf({"controller.k=[1"})
                .find("--set controller.k=[1: the value is not valid "
                      "YAML"),
            std::string::npos);
  // An expression found non-finite over the run is traced to the --set too.
  EXPECT_NE(ErrorOf({"disturbance.v=1/(t-2)"}).find("--set disturbance.v=1/(t-2): "),
            std::string::npos);
  // Keys the set does not touch keep their file positions.
  EXPECT_NE(ErrorOf({"followers[0].distance=-1"}).find("--set followers[0].distance=-1"),
            std::string::npos);
}

TEST(SetOption, KeysOutsideTheSetKeepTheirLineInTheFile) {
  const std::string bad_file = std::string(testing::kPaperSquareYaml) + "extra: 1\n";
  try {
    ParseScene(bad_file, "paper.yaml", {ParseSetOption("controller.k=6")});
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()).rfind("paper.yaml:18:1: extra: unknown key", 0), 0u)
        << error.what();
  }
}

TEST(ExpandSceneKeyPath, ExpandsStarsOverTheListsThere) {
  const std::vector<std::string> paths = ExpandSceneKeyPath(testing::kPaperSquareYaml, "paper.yaml",
                                                            {}, "followers[*].start.theta", "draw");
  EXPECT_EQ(paths, (std::vector<std::string>{"followers[0].start.theta", "followers[1].start.theta",
                                             "followers[2].start.theta"}));
  EXPECT_EQ(ExpandSceneKeyPath(testing::kPaperSquareYaml, "paper.yaml", {}, "controller.k", "d"),
            std::vector<std::string>{"controller.k"});
}

}  // namespace
}  // namespace formation
