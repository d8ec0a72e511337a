// Replays tests/fuzz_regressions/: every input the fuzzers ever choked on, and hand-made nasty
// ones, must end in InputError (or load), never crash or throw anything else.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "model/mesh.h"
#include "model/robot_model.h"
#include "input/expression.h"
#include "scene/scene_loader.h"
#include "sim/trajectory_reader.h"
#include "test_util.h"

namespace formation {
namespace {

namespace fs = std::filesystem;

const fs::path kRegressions = fs::path(FORMATION_SOURCE_DIR) / "tests" / "fuzz_regressions";

std::vector<fs::path> Inputs(const std::string& target) {
  std::vector<fs::path> inputs;
  for (const auto& entry : fs::directory_iterator(kRegressions / target))
    inputs.push_back(entry.path());
  std::sort(inputs.begin(), inputs.end());
  return inputs;
}

using testing::ReadFile;

TEST(FuzzRegressions, SceneInputsEndInInputErrorOrLoad) {
  const auto inputs = Inputs("scene_fuzz");
  EXPECT_FALSE(inputs.empty());
  for (const fs::path& input : inputs) {
    SCOPED_TRACE(input.filename().string());
    try {
      ParseScene(ReadFile(input), input.filename().string());
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(input.filename().string()), std::string::npos);
    }
  }
}

TEST(FuzzRegressions, ExpressionInputsEndInInputErrorOrEvaluate) {
  const auto inputs = Inputs("expression_fuzz");
  EXPECT_FALSE(inputs.empty());
  for (const fs::path& input : inputs) {
    SCOPED_TRACE(input.filename().string());
    try {
      const Expression expression(ReadFile(input), "fuzz");
      expression.Evaluate(0.5);
    } catch (const InputError&) {
    }
  }
}

TEST(FuzzRegressions, MeshAndModelInputsEndInInputErrorOrLoad) {
  const auto inputs = Inputs("model_fuzz");
  EXPECT_FALSE(inputs.empty());
  for (const fs::path& input : inputs) {
    SCOPED_TRACE(input.filename().string());
    const std::string bytes = ReadFile(input);
    if (bytes.empty()) continue;
    const bool model = bytes[0] & 1;  // as tools/fuzz/model_fuzz.cc reads it
    const fs::path file = fs::path(::testing::TempDir()) / (model ? "replay.yaml" : "replay.obj");
    std::ofstream(file, std::ios::binary) << bytes.substr(1);
    try {
      if (model) {
        LoadRobotModel(file.string());
      } else {
        LoadObjMesh(file.string());
      }
    } catch (const InputError&) {
    }
  }
}

// As tools/fuzz/urdf_fuzz.cc reads them: the first byte modulo 3 picks a URDF beside the
// Burger's meshes, a sidecar beside the Burger's URDF, or an STL mesh. (Under AddressSanitizer
// and valgrind, a text cut inside a UTF-8 sequence read past its end in TinyXML.)
TEST(FuzzRegressions, UrdfSidecarAndStlInputsEndInInputErrorOrLoad) {
  const auto inputs = Inputs("urdf_fuzz");
  EXPECT_FALSE(inputs.empty());
  const fs::path burger = fs::path(FORMATION_SOURCE_DIR) / "models" / "turtlebot3_burger";
  const fs::path dir = testing::FreshTempDirectory("urdf_fuzz_replay");
  fs::create_directories(dir);
  fs::create_directory_symlink(burger / "meshes", dir / "meshes");
  for (const fs::path& input : inputs) {
    SCOPED_TRACE(input.filename().string());
    const std::string bytes = ReadFile(input);
    if (bytes.empty()) continue;
    const int kind = static_cast<unsigned char>(bytes[0]) % 3;
    fs::remove(dir / "robot.formation.yaml");
    const fs::path file = dir / (kind == 2 ? "mesh.stl" : kind == 1 ? "robot.formation.yaml"
                                                                    : "robot.urdf");
    if (kind == 1) {
      fs::copy_file(burger / "turtlebot3_burger.urdf", dir / "robot.urdf",
                    fs::copy_options::overwrite_existing);
    }
    std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes.substr(1);
    try {
      if (kind == 2) {
        LoadMesh(file.string());
      } else {
        LoadRobotModel((dir / "robot.urdf").string());
      }
    } catch (const InputError&) {
    }
  }
}

TEST(FuzzRegressions, TrajectoryInputsEndInInputErrorOrLoad) {
  const Scene scene =
      ParseScene(ReadFile(fs::path(FORMATION_SOURCE_DIR) / "scenes" / "paper_square.yaml"),
                 "paper_square.yaml");
  const auto inputs = Inputs("trajectory_fuzz");
  EXPECT_FALSE(inputs.empty());
  for (const fs::path& input : inputs) {
    SCOPED_TRACE(input.filename().string());
    try {
      ReadTrajectoryCsv(input.string(), scene);
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(input.filename().string()), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace formation
