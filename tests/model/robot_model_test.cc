#include "model/robot_model.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "model/model_test_util.h"
#include "test_util.h"

namespace formation {
namespace {

namespace fs = std::filesystem;

const std::string kModels = std::string(FORMATION_SOURCE_DIR) + "/models/";

using testing::ReadFile;

// A copy of the shipped model (and its meshes) with one text replaced, in a temp folder.
std::string BrokenModel(const std::string& name, const std::string& from, const std::string& to) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("model_" + name);
  fs::create_directories(dir);
  for (const char* mesh : {"diffbot_chassis.obj", "diffbot_wheel.obj"}) {
    fs::copy_file(kModels + mesh, dir / mesh, fs::copy_options::overwrite_existing);
  }
  std::string text = ReadFile(kModels + "diffbot.yaml");
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  std::ofstream(dir / "diffbot.yaml") << text;
  return (dir / "diffbot.yaml").string();
}

using testing::ExpectLoadError;

TEST(RobotModel, LoadsTheShippedRobot) {
  const RobotModel model = LoadRobotModel(kModels + "diffbot.yaml");
  EXPECT_EQ(model.name, "diffbot");
  EXPECT_DOUBLE_EQ(model.wheel_radius, 0.1);
  EXPECT_DOUBLE_EQ(model.track, 0.3);
  EXPECT_NEAR(model.top_speed(), 3.5, 1e-12);
  EXPECT_EQ(model.casters.size(), 2u);
  EXPECT_GT(model.chassis_mesh.triangle_count(), 10);
  EXPECT_EQ(model.chassis_mesh.indices.size() % 3, 0u);
  EXPECT_GT(model.wheel_mesh.triangle_count(), 40);
  EXPECT_GT(model.footprint_radius(), 0.25);
  EXPECT_LT(model.footprint_radius(), 0.4);
}

TEST(RobotModel, MissingKeyIsReported) {
  ExpectLoadError(BrokenModel("missing", "  mass: 8.0                      # kg\n", ""),
              {"diffbot.yaml", "chassis", "missing required key 'mass'"});
}

TEST(RobotModel, NonPhysicalValuesAreRejected) {
  ExpectLoadError(BrokenModel("zero_mass", "mass: 8.0", "mass: 0"),
              {"chassis.mass", "Violated constraint: mass > 0"});
  ExpectLoadError(BrokenModel("negative_radius", "radius: 0.1 ", "radius: -0.1 "),
              {"wheels.radius", "-0.1"});
  ExpectLoadError(BrokenModel("huge_inertia", "inertia: [0.04, 0.08, 0.08]", "inertia: [0.04, 1e9, 0.08]"),
              {"chassis.inertia[1]"});
}

TEST(RobotModel, MissingMeshIsReportedWithTheModelKey) {
  ExpectLoadError(BrokenModel("no_mesh", "mesh: diffbot_wheel.obj", "mesh: nowhere.obj"),
              {"wheels.mesh", "nowhere.obj", "cannot open"});
}

TEST(RobotModel, MalformedMeshIsReported) {
  const std::string path = BrokenModel("bad_mesh", "mesh: diffbot_wheel.obj", "mesh: bad.obj");
  std::ofstream(fs::path(path).parent_path() / "bad.obj") << "this is not an OBJ file\n";
  ExpectLoadError(path, {"bad.obj", "no faces"});
  std::ofstream(fs::path(path).parent_path() / "bad.obj") << "v 0 0 0\nv 1 0 0\nf 1 2 9\n";
  ExpectLoadError(path, {"bad.obj"});
}

TEST(Mesh, TriangulatesPolygonsIntoOneIndexBuffer) {
  const fs::path path = fs::path(::testing::TempDir()) / "quad.obj";
  std::ofstream(path) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  const Mesh mesh = LoadObjMesh(path.string());
  EXPECT_EQ(mesh.vertex_count(), 4);
  EXPECT_EQ(mesh.triangle_count(), 2);
}

}  // namespace
}  // namespace formation
