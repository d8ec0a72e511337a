#include "model/urdf_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "model/mesh.h"
#include "model/model_cache.h"
#include "run/run_scene.h"
#include "scene/scene_loader.h"
#include "model/model_test_util.h"
#include "test_util.h"

namespace formation {
namespace {

namespace fs = std::filesystem;

const std::string kModels = std::string(FORMATION_SOURCE_DIR) + "/models/";

// The shipped diffbot (models/diffbot.yaml) described in URDF: the root link at the axle
// midpoint, so that every number passes through unchanged. The wheels' inertia is written to 17
// digits because the model file computes it (½ m r² is 0.0025000000000000005 in doubles): with
// 0.0025, one unit in the last place, the limited paper square's robots end 1.6 m apart after
// 10 s under Bullet (its chattering followers amplify any difference).
std::string DiffbotUrdf() {
  const std::string chassis = kModels + "diffbot_chassis.obj";
  std::string text = R"(<?xml version="1.0"?>
<robot name="diffbot_urdf">
  <link name="chassis">
    <inertial><origin xyz="0 0 -0.03"/><mass value="8"/>
      <inertia ixx="0.04" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.08"/></inertial>
    <collision><geometry><mesh filename="file://CHASSIS"/></geometry></collision>
    <visual><geometry><mesh filename="file://CHASSIS"/></geometry></visual>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="chassis"/><child link="left_wheel"/>
    <origin xyz="0 0.15 0"/><axis xyz="0 1 0"/><limit effort="8" velocity="35"/>
  </joint>
  <link name="left_wheel">
    <inertial><mass value="0.5"/>
      <inertia ixx="0.0012500000000000002" ixy="0" ixz="0" iyy="0.0025000000000000005" iyz="0" izz="0.0012500000000000002"/></inertial>
    <collision><origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.1" length="0.04"/></geometry></collision>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="chassis"/><child link="right_wheel"/>
    <origin xyz="0 -0.15 0"/><axis xyz="0 1 0"/><limit effort="8" velocity="35"/>
  </joint>
  <link name="right_wheel">
    <inertial><mass value="0.5"/>
      <inertia ixx="0.0012500000000000002" ixy="0" ixz="0" iyy="0.0025000000000000005" iyz="0" izz="0.0012500000000000002"/></inertial>
    <collision><origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.1" length="0.04"/></geometry></collision>
  </link>
  <joint name="rear_caster_joint" type="fixed">
    <parent link="chassis"/><child link="rear_caster"/><origin xyz="-0.22 0 -0.07"/>
  </joint>
  <link name="rear_caster">
    <inertial><mass value="0.05"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
    <collision><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
  <joint name="front_caster_joint" type="fixed">
    <parent link="chassis"/><child link="front_caster"/><origin xyz="0.13 0 -0.067"/>
  </joint>
  <link name="front_caster">
    <inertial><mass value="0.05"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
    <collision><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
  <gazebo reference="left_wheel"><mu1>0.9</mu1></gazebo>
  <gazebo reference="right_wheel"><mu1>0.9</mu1></gazebo>
</robot>
)";
  for (size_t at; (at = text.find("CHASSIS")) != std::string::npos;) {
    text.replace(at, 7, chassis);
  }
  return text;
}

// `text` as NAME.urdf in a folder of its own (with `sidecar` beside it unless empty).
std::string WriteUrdf(const std::string& name, const std::string& text,
                      const std::string& sidecar = "tracker: {heading_gain: 20, speed_gain: 3}\n") {
  const fs::path dir = fs::path(::testing::TempDir()) / ("urdf_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / (name + ".urdf")) << text;
  if (!sidecar.empty()) std::ofstream(dir / (name + ".formation.yaml")) << sidecar;
  return (dir / (name + ".urdf")).string();
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

using testing::ExpectLoadError;

TEST(UrdfModel, ShippedRobotsLoadToTheirSpecifications) {
  struct Spec {
    const char* file;
    double mass, radius, track, top_speed;
  };
  // ROBOTIS e-Manual and the Pioneer 3-DX datasheet (models/README.md).
  for (const Spec& spec : {Spec{"turtlebot3_burger/turtlebot3_burger.urdf", 1.0, 0.033, 0.160, 0.22},
                           Spec{"turtlebot3_waffle_pi/turtlebot3_waffle_pi.urdf", 1.8, 0.033, 0.287, 0.26},
                           Spec{"pioneer3dx/pioneer3dx.urdf", 9.0, 0.0975, 0.33, 1.2}}) {
    SCOPED_TRACE(spec.file);
    const RobotModel model = LoadRobotModel(kModels + spec.file);
    EXPECT_NEAR(model.total_mass(), spec.mass, 0.05 * spec.mass);
    EXPECT_NEAR(model.wheel_radius, spec.radius, 1e-9);
    EXPECT_NEAR(model.track, spec.track, 1e-9);
    EXPECT_NEAR(model.top_speed(), spec.top_speed, 1e-9);
    EXPECT_GE(model.casters.size(), 1u);
    EXPECT_GT(model.chassis_visual.triangle_count(), model.chassis_mesh.triangle_count());
    EXPECT_GT(model.wheel_mesh.triangle_count(), 20);
    EXPECT_GT(model.max_torque, 0.0);
  }
  // The Waffle Pi's published in-place yaw rate is 1.82 rad/s; its wheels give 2 v / track.
  EXPECT_NEAR(LoadRobotModel(kModels + "turtlebot3_waffle_pi/turtlebot3_waffle_pi.urdf")
                  .top_yaw_rate(),
              1.82, 0.01);
}

TEST(UrdfModel, ADiffbotInUrdfIsTheModelFilesRobot) {
  const RobotModel yaml = LoadRobotModel(kModels + "diffbot.yaml");
  const RobotModel urdf = LoadRobotModel(WriteUrdf("diffbot", DiffbotUrdf()));
  EXPECT_EQ(urdf.name, "diffbot_urdf");
  EXPECT_DOUBLE_EQ(urdf.chassis_mass, yaml.chassis_mass);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(urdf.chassis_com[k], yaml.chassis_com[k]) << k;
    EXPECT_DOUBLE_EQ(urdf.chassis_inertia[k], yaml.chassis_inertia[k]) << k;
  }
  EXPECT_DOUBLE_EQ(urdf.wheel_radius, yaml.wheel_radius);
  EXPECT_DOUBLE_EQ(urdf.wheel_mass, yaml.wheel_mass);
  EXPECT_DOUBLE_EQ(urdf.wheel_axial_inertia, yaml.wheel_axial_inertia);
  EXPECT_DOUBLE_EQ(urdf.wheel_radial_inertia, yaml.wheel_radial_inertia);
  EXPECT_DOUBLE_EQ(urdf.track, yaml.track);
  EXPECT_DOUBLE_EQ(urdf.wheel_friction, yaml.wheel_friction);
  EXPECT_DOUBLE_EQ(urdf.max_torque, yaml.max_torque);
  EXPECT_DOUBLE_EQ(urdf.max_speed, yaml.max_speed);
  EXPECT_DOUBLE_EQ(urdf.caster_mass, yaml.caster_mass);
  EXPECT_DOUBLE_EQ(urdf.heading_gain, yaml.heading_gain);
  EXPECT_DOUBLE_EQ(urdf.speed_gain, yaml.speed_gain);
  ASSERT_EQ(urdf.casters.size(), yaml.casters.size());
  for (size_t c = 0; c < yaml.casters.size(); ++c) {
    EXPECT_NEAR(urdf.casters[c].x, yaml.casters[c].x, 1e-15);
    EXPECT_NEAR(urdf.casters[c].y, yaml.casters[c].y, 1e-15);
    EXPECT_NEAR(urdf.casters[c].radius, yaml.casters[c].radius, 1e-15);
    EXPECT_NEAR(urdf.casters[c].clearance, yaml.casters[c].clearance, 1e-15);
  }
  EXPECT_EQ(urdf.chassis_mesh.positions, yaml.chassis_mesh.positions);
}

// The paper's limited square for `seconds` on `backend` with every robot on `model`: the robots'
// poses at every control step.
std::vector<double> Poses(const std::string& model, const std::string& backend, double seconds,
                          const std::string& scene_file) {
  Scene scene = LoadSceneFile(FORMATION_SOURCE_DIR "/scenes/" + scene_file);
  scene.time.duration = seconds;
  for (RobotSpec& robot : scene.robots) robot.model = model;
  RunRequest request;
  request.scene = &scene;
  request.backend = backend;
  SteppedRun run(request);
  std::vector<double> poses;
  while (!run.done()) {
    run.Step();
    const RobotStates& truth = *run.truth();
    for (size_t i = 0; i < truth.x.size(); ++i) {
      poses.insert(poses.end(), {truth.x[i], truth.y[i], truth.theta[i]});
    }
  }
  EXPECT_EQ(run.Finish().summary.status, RunStatus::kOk);
  return poses;
}

TEST(UrdfModel, AUrdfAndAModelFileOfOneRobotGiveOneTrajectory) {
  const std::string urdf = WriteUrdf("diffbot_run", DiffbotUrdf());
  for (const char* backend : {"bullet", "ode", "mujoco"}) {
    SCOPED_TRACE(backend);
    const std::vector<double> from_yaml = Poses(kModels + "diffbot.yaml", backend, 10.0, "paper_square_limited.yaml");
    const std::vector<double> from_urdf = Poses(urdf, backend, 10.0, "paper_square_limited.yaml");
    ASSERT_EQ(from_yaml.size(), from_urdf.size());
    ASSERT_GT(from_yaml.size(), 1000u);
    double worst = 0.0;
    for (size_t k = 0; k < from_yaml.size(); ++k) {
      ASSERT_TRUE(std::isfinite(from_yaml[k]) && std::isfinite(from_urdf[k])) << k;
      worst = std::max(worst, std::abs(from_yaml[k] - from_urdf[k]));
    }
    EXPECT_LE(worst, 1e-9);
  }
}

TEST(UrdfModel, EveryUnusableUrdfIsNamedWithItsPartAndWhy) {
  const std::string good = DiffbotUrdf();
  const std::string third_wheel = R"(<joint name="third_wheel_joint" type="continuous">
    <parent link="chassis"/><child link="third_wheel"/>
    <origin xyz="0.1 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <link name="third_wheel"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  </robot>)";
  ExpectLoadError(WriteUrdf("three", Replace(good, "</robot>", third_wheel)),
              {"three.urdf", "3 candidate wheels", "'left_wheel_joint'", "'third_wheel_joint'"});
  const std::string no_right = Replace(good, R"(<joint name="right_wheel_joint" type="continuous">)",
                                       R"(<joint name="right_wheel_joint" type="fixed">)");
  ExpectLoadError(WriteUrdf("one_wheel", no_right), {"one_wheel.urdf", "no wheel pair", "found 1"});
  const std::string tilted = Replace(good, R"(<origin xyz="0 0.15 0"/><axis xyz="0 1 0"/>)",
                                     R"(<origin xyz="0 0.15 0"/><axis xyz="0 1 0.3"/>)");
  ExpectLoadError(WriteUrdf("tilted", tilted),
              {"tilted.urdf", "joint 'left_wheel_joint'", "not horizontal"});
  const std::string staggered = Replace(good, R"(<origin xyz="0 0.15 0"/><axis xyz="0 1 0"/>)",
                                        R"(<origin xyz="0.05 0.15 0"/><axis xyz="0 1 0"/>)");
  ExpectLoadError(WriteUrdf("staggered", staggered),
              {"staggered.urdf", "'left_wheel_joint' and 'right_wheel_joint'", "one axle"});
  const std::string weightless = Replace(good, R"(<inertial><mass value="0.5"/>
      <inertia ixx="0.0012500000000000002" ixy="0" ixz="0" iyy="0.0025000000000000005" iyz="0" izz="0.0012500000000000002"/></inertial>)", "");
  ExpectLoadError(WriteUrdf("weightless", weightless),
              {"weightless.urdf", "link 'left_wheel'", "zero or missing inertia"});
  const std::string no_chassis_inertia = Replace(good, R"(<inertial><origin xyz="0 0 -0.03"/><mass value="8"/>
      <inertia ixx="0.04" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.08"/></inertial>)", "");
  ExpectLoadError(WriteUrdf("no_inertia", no_chassis_inertia),
              {"no_inertia.urdf", "link 'chassis'", "zero or missing inertia"});
  const std::string missing_mesh = Replace(good, "diffbot_chassis.obj", "no_such_chassis.obj");
  ExpectLoadError(WriteUrdf("missing_mesh", missing_mesh),
              {"missing_mesh.urdf", "link 'chassis'", "no_such_chassis.obj"});
  const std::string dae = Replace(good, "diffbot_chassis.obj", "diffbot_chassis.dae");
  ExpectLoadError(WriteUrdf("dae", dae), {"dae.urdf", ".dae format", "OBJ (.obj) or STL (.stl)"});
  // Without the rear caster the centre of mass is on the axle line, ahead of nothing: the front
  // caster alone does not hold it (it is 3 mm clear), and moved back it tips.
  const std::string tips = Replace(Replace(good, R"(<origin xyz="-0.22 0 -0.07"/>)",
                                           R"(<origin xyz="-0.22 0 0.05"/>)"),
                                   R"(<origin xyz="0 0 -0.03"/><mass value="8"/>)",
                                   R"(<origin xyz="-0.05 0 -0.03"/><mass value="8"/>)");
  ExpectLoadError(WriteUrdf("tips", tips), {"tips.urdf", "cannot stand", "centre of mass"});
  const std::string no_limits = Replace(Replace(good, R"(<limit effort="8" velocity="35"/>)", ""),
                                        R"(<limit effort="8" velocity="35"/>)", "");
  ExpectLoadError(WriteUrdf("no_limits", no_limits),
              {"no_limits.urdf", "<limit effort>", "wheels.max_torque", "no_limits.formation.yaml"});
  ExpectLoadError(WriteUrdf("not_xml", "<robot name='x'><link name='a'>"),
              {"not_xml.urdf", "not a URDF liburdfdom can read"});
  ExpectLoadError(WriteUrdf("bad_sidecar", good, "tracker: {heading_gain: -1, speed_gain: 3}\n"),
              {"bad_sidecar.formation.yaml:1", "tracker.heading_gain", ">= 0"});
}

// What a hostile probe found passing silently or refused with the wrong reason: each is now
// refused naming the link or joint, the element and the value.
TEST(UrdfModel, NonFiniteOrMeaninglessNumbersAreRefusedNamingWhere) {
  const std::string good = DiffbotUrdf();
  const std::string chassis_mass = R"(<mass value="8"/>)";
  const std::string wheel_cylinder = R"(<cylinder radius="0.1" length="0.04"/>)";
  const std::string left_axis = R"(<origin xyz="0 0.15 0"/><axis xyz="0 1 0"/>)";
  const std::string chassis_mesh = R"(<collision><geometry><mesh filename="file://)";
  struct Case {
    std::string name, from, to;
    std::vector<std::string> says;
  };
  const std::vector<Case> cases = {
      {"mass_nan", chassis_mass, R"(<mass value="nan"/>)",
       {"link 'chassis'", "<mass value=\"nan\">", "not a finite number"}},
      {"mass_word", chassis_mass, R"(<mass value="heavy"/>)",
       {"link 'chassis'", "<mass value=\"heavy\">", "expected a number"}},
      {"mass_huge", chassis_mass, R"(<mass value="1e300"/>)",
       {"link 'chassis'", "1e+300: must be in [0, 10000] kg"}},
      {"inertia_nan", R"(iyy="0.08")", R"(iyy="nan")",
       {"link 'chassis'", "<inertia iyy=\"nan\">", "not a finite number"}},
      {"origin_nan", R"(<origin xyz="0 0 -0.03"/>)", R"(<origin xyz="0 nan -0.03"/>)",
       {"link 'chassis' <inertial>", "<origin xyz=\"0 nan -0.03\">"}},
      {"scale_nan", chassis_mesh, R"(<collision><geometry><mesh scale="nan 1 1" filename="file://)",
       {"link 'chassis' <collision>", "<mesh scale=\"nan 1 1\">", "not a finite number"}},
      {"scale_zero", chassis_mesh, R"(<collision><geometry><mesh scale="0 0 0" filename="file://)",
       {"<mesh scale=\"0 0 0\">", "0: must be in (0, 100]"}},
      {"scale_huge", chassis_mesh,
       R"(<collision><geometry><mesh scale="1e10 1 1" filename="file://)",
       {"<mesh scale=\"1e10 1 1\">", "1e+10: must be in (0, 100]"}},
      {"radius_negative", wheel_cylinder, R"(<cylinder radius="-0.1" length="0.04"/>)",
       {"link 'left_wheel' <collision>", "<cylinder radius=\"-0.1\">", "must be in (0, 100] m"}},
      {"radius_zero", wheel_cylinder, R"(<cylinder radius="0" length="0.04"/>)",
       {"link 'left_wheel' <collision>", "<cylinder radius=\"0\">", "must be in (0, 100] m"}},
      {"radius_nan", wheel_cylinder, R"(<cylinder radius="nan" length="0.04"/>)",
       {"link 'left_wheel' <collision>", "<cylinder radius=\"nan\">", "not a finite number"}},
      {"axis_zero", left_axis, R"(<origin xyz="0 0.15 0"/><axis xyz="0 0 0"/>)",
       {"joint 'left_wheel_joint'", "<axis xyz=\"0 0 0\">", "a zero axis has no direction"}},
      {"effort_zero", R"(<limit effort="8" velocity="35"/>)", R"(<limit effort="0" velocity="35"/>)",
       {"joint 'left_wheel_joint'", "<limit effort=\"0\">", "must be > 0"}},
      {"effort_huge", R"(<limit effort="8" velocity="35"/>)",
       R"(<limit effort="1e300" velocity="1e300"/>)",
       {"joint 'left_wheel_joint'", "<limit effort=\"1e300\">", "must be in [0, 10000] N m"}},
      {"wheel_inertia_huge", R"(iyy="0.0025000000000000005")", R"(iyy="1e300")",
       {"link 'left_wheel'", "<inertia iyy=\"1e300\">", "must be in [0, 1000] kg m²"}},
      {"chassis_moment", R"(izz="0.08")", R"(izz="100")",
       {"link 'chassis'", "its z moment 100", "above 10 kg m²"}},
      {"control_name", R"(<robot name="diffbot_urdf">)", "<robot name=\"diff\x1b[31mbot\">",
       {"<robot name=...>", "control character (byte 27)"}},
      {"no_package", "file://" + kModels + "diffbot_chassis.obj", "package:///etc/passwd",
       {"link 'chassis'", "package:// names no package"}},
  };
  for (const Case& each : cases) {
    SCOPED_TRACE(each.name);
    ExpectLoadError(WriteUrdf(each.name, Replace(good, each.from, each.to)), each.says);
  }
  // A mesh within ±100 m whose scale takes it beyond.
  const fs::path far = fs::path(::testing::TempDir()) / "urdf_far_mesh.obj";
  std::ofstream(far) << "v 0 0 0\nv 60 0 0\nv 0 0.1 0\nf 1 2 3\n";
  ExpectLoadError(WriteUrdf("scale_reach", Replace(Replace(good, chassis_mesh,
                                                           R"(<collision><geometry><mesh scale="2 1 1" filename="file://)"),
                                                   kModels + "diffbot_chassis.obj", far.string())),
                  {"link 'chassis'", "scaled by (2, 1, 1)", "reaches 120 m (limit ±100 m)"});
  // The sidecar's limits have the bounds of the URDF's.
  const std::string no_limits =
      Replace(Replace(good, R"(<limit effort="8" velocity="35"/>)", ""),
              R"(<limit effort="8" velocity="35"/>)", "");
  ExpectLoadError(WriteUrdf("sidecar_torque", no_limits,
                            "tracker: {heading_gain: 20, speed_gain: 3}\n"
                            "wheels: {max_torque: 1e300, max_speed: 35}\n"),
                  {"sidecar_torque.formation.yaml", "max_torque", "in (0, 1e4] N m"});
}

// TinyXML 2.6.2, which liburdfdom parses with, reads past the end of a text that ends inside a
// UTF-8 sequence (found by tools/fuzz.sh's urdf_fuzz and valgrind): such text never reaches it.
TEST(UrdfModel, TextThatIsNotUtf8OrHoldsNulIsRefusedWithItsOffset) {
  const std::string good = DiffbotUrdf();
  ExpectLoadError(WriteUrdf("cut_sequence", good + "\xd0"),
                  {"cut_sequence.urdf", "byte " + std::to_string(good.size()),
                   "not well-formed UTF-8"});
  ExpectLoadError(WriteUrdf("overlong", Replace(good, "diffbot_urdf", "diff\xc0\xaf" "bot")),
                  {"overlong.urdf", "not well-formed UTF-8"});
  ExpectLoadError(WriteUrdf("surrogate", Replace(good, "diffbot_urdf", "diff\xed\xa0\x80" "bot")),
                  {"surrogate.urdf", "not well-formed UTF-8"});
  ExpectLoadError(WriteUrdf("nul", Replace(good, "diffbot_urdf", std::string("diff\0bot", 7))),
                  {"nul.urdf", "is a NUL"});
  // Well-formed multi-byte text is a URDF like any other.
  EXPECT_NO_THROW(LoadRobotModel(WriteUrdf("utf8", Replace(good, "diffbot_urdf", "diffbot_ü_漢"))));
}

// tinyobjloader reads "nan" and "inf" as 0 (1e30 it keeps, and the bound refuses it); a
// symlink loop is no missing file.
TEST(UrdfModel, MeshVerticesThatAreNoNumbersAndLoopingLinksAreNamed) {
  const fs::path dir = fs::path(::testing::TempDir()) / "mesh_probe";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const std::string value : {"nan", "inf", "-inf", "1e30", "0x"}) {
    const fs::path obj = dir / ("v_" + value + ".obj");
    std::ofstream(obj) << "# a triangle\nv 0 0 0\nv " << value << " 0 0\nv 0 1 0\nf 1 2 3\n";
    try {
      LoadMesh(obj.string());
      ADD_FAILURE() << "no error for " << value;
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(obj.string() + ":3: vertex coordinate \"" + value +
                                               "\" is not a finite number within ±100 m"),
                std::string::npos)
          << error.what();
    }
  }
  fs::create_symlink(dir / "b.obj", dir / "a.obj");
  fs::create_symlink(dir / "a.obj", dir / "b.obj");
  try {
    LoadMesh((dir / "a.obj").string());
    ADD_FAILURE() << "no error for a symlink loop";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("Too many levels of symbolic links"),
              std::string::npos)
        << error.what();
  }
}

TEST(UrdfModel, TheSidecarGivesWhatUrdfDoesNotCarry) {
  const std::string no_limits = Replace(Replace(DiffbotUrdf(), R"(<limit effort="8" velocity="35"/>)", ""),
                                        R"(<limit effort="8" velocity="35"/>)", "");
  const RobotModel model = LoadRobotModel(
      WriteUrdf("sidecar", Replace(no_limits, "<mu1>0.9</mu1>", "<mu1>0.7</mu1>"),
                "tracker: {heading_gain: 12, speed_gain: 2}\n"
                "wheels: {max_torque: 5, max_speed: 20}\ncasters: {clearance: 0.001}\n"));
  EXPECT_DOUBLE_EQ(model.heading_gain, 12.0);
  EXPECT_DOUBLE_EQ(model.speed_gain, 2.0);
  EXPECT_DOUBLE_EQ(model.max_torque, 5.0);
  EXPECT_DOUBLE_EQ(model.max_speed, 20.0);
  EXPECT_DOUBLE_EQ(model.casters[0].clearance, 0.001);
  // One wheel's <gazebo> mu1 lowered: the model takes the smaller.
  EXPECT_DOUBLE_EQ(model.wheel_friction, 0.7);
  bool said = false;
  for (const std::string& line : model.derivation) {
    said = said || line.find("wheels.max_speed 20") != std::string::npos;
  }
  EXPECT_TRUE(said);
  // Without a sidecar the gains are the defaults, and it says so.
  const RobotModel bare = LoadRobotModel(WriteUrdf("bare", DiffbotUrdf(), ""));
  EXPECT_DOUBLE_EQ(bare.heading_gain, 20.0);
  bool default_said = false;
  for (const std::string& line : bare.derivation) {
    default_said = default_said || line.find("tracker.heading_gain 20: the default") != std::string::npos;
  }
  EXPECT_TRUE(default_said);
}

// Keys under a scene's model: override the sidecar, and the resolved scene states every value
// a URDF robot took from a sidecar or a default, so that it repeats the run.
TEST(UrdfModel, TheScenesModelKeysOverrideTheSidecarAndTheResolvedSceneStatesThem) {
  const std::string urdf = WriteUrdf("scene_keys", DiffbotUrdf(), "tracker: {heading_gain: 12}\n");
  const Scene scene = ParseScene("name: keys\ntime: {duration: 1, dt: 0.01}\nmodel: {file: " + urdf +
                                     ", tracker: {speed_gain: 1.5}, wheels: {friction: 0.6}}\n"
                                     "leader: {name: a, start: {x: 0, y: 0}, path: {x: t, y: '0'}}\n"
                                     "followers:\n  - {name: b, distance: 1, angle: 0, start: "
                                     "{x: -1, y: 0}}\n",
                                 "keys.yaml");
  const std::vector<SharedRobotModel> models = SceneRobotModels(scene);
  EXPECT_DOUBLE_EQ(models[0]->heading_gain, 12.0);  // the sidecar's
  EXPECT_DOUBLE_EQ(models[0]->speed_gain, 1.5);     // the scene's
  EXPECT_DOUBLE_EQ(models[0]->wheel_friction, 0.6);
  EXPECT_EQ(models[0].get(), models[1].get());
  const Scene resolved = ParseScene(ResolvedSceneYaml(WithModelValues(scene)), "resolved.yaml");
  const ModelSettings& stated = resolved.robots[1].model_settings;
  ASSERT_TRUE(stated.heading_gain && stated.speed_gain && stated.friction && stated.max_torque &&
              stated.max_speed);
  EXPECT_DOUBLE_EQ(*stated.heading_gain, 12.0);
  EXPECT_DOUBLE_EQ(*stated.speed_gain, 1.5);
  EXPECT_DOUBLE_EQ(*stated.friction, 0.6);
  EXPECT_DOUBLE_EQ(*stated.max_torque, 8.0);
  EXPECT_DOUBLE_EQ(*stated.max_speed, 35.0);
  EXPECT_FALSE(stated.caster_clearance);  // the URDF places its casters itself
}

TEST(UrdfModel, PackageMeshesAreFoundAboveTheUrdfOrOnTheSearchPath) {
  // my_robot/urdf/my_robot.urdf naming package://my_robot/meshes/chassis.obj.
  const fs::path root = fs::path(::testing::TempDir()) / "urdf_packages";
  fs::remove_all(root);
  fs::create_directories(root / "my_robot" / "urdf");
  fs::create_directories(root / "shared" / "parts" / "meshes");
  fs::copy_file(kModels + "diffbot_chassis.obj", root / "shared" / "parts" / "meshes" / "c.obj");
  const std::string text = Replace(Replace(DiffbotUrdf(), "file://" + kModels + "diffbot_chassis.obj",
                                           "package://parts/meshes/c.obj"),
                                   "file://" + kModels + "diffbot_chassis.obj",
                                   "package://parts/meshes/c.obj");
  std::ofstream(root / "my_robot" / "urdf" / "my_robot.urdf") << text;
  const std::string path = (root / "my_robot" / "urdf" / "my_robot.urdf").string();
  ExpectLoadError(path, {"my_robot.urdf", "package://parts/meshes/c.obj", "package 'parts'",
                     "--model-path"});
  const std::vector<std::string> search = {(root / "shared").string()};
  EXPECT_EQ(LoadRobotModel(path, {}, search).chassis_mesh.vertex_count(),
            LoadRobotModel(kModels + "diffbot.yaml").chassis_mesh.vertex_count());
  // The search path is the request's, not the process's: a model found through one request's
  // path is not found (from the cache or otherwise) by a request without it.
  EXPECT_NO_THROW(CachedRobotModel(path, {}, search));
  EXPECT_THROW(CachedRobotModel(path, {}, {}), InputError);
  ExpectLoadError(path, {"package 'parts'"});
  // The URDF's own package, an ancestor folder of its name, needs no search path.
  fs::create_directories(root / "parts" / "urdf");
  fs::create_directories(root / "parts" / "meshes");
  fs::copy_file(kModels + "diffbot_chassis.obj", root / "parts" / "meshes" / "c.obj");
  std::ofstream(root / "parts" / "urdf" / "parts.urdf") << text;
  EXPECT_NO_THROW(LoadRobotModel((root / "parts" / "urdf" / "parts.urdf").string()));
}

// The chassis as triangles: the same faces from the OBJ, a binary STL and an ASCII STL.
TEST(Mesh, StlBinaryAndAsciiReadAsTheObj) {
  const Mesh obj = LoadObjMesh(kModels + "diffbot_chassis.obj");
  const fs::path dir = fs::path(::testing::TempDir()) / "stl";
  fs::create_directories(dir);
  std::string binary(80, ' ');
  const auto put = [&binary](std::uint32_t value) {
    for (int b = 0; b < 4; ++b) binary.push_back(static_cast<char>(value >> (8 * b) & 0xff));
  };
  put(static_cast<std::uint32_t>(obj.triangle_count()));
  std::string ascii = "solid chassis\n";
  for (int t = 0; t < obj.triangle_count(); ++t) {
    for (int k = 0; k < 3; ++k) put(0);  // normal
    ascii += "facet normal 0 0 0\nouter loop\n";
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = obj.indices[static_cast<size_t>(3 * t + c)];
      ascii += "vertex";
      for (int axis = 0; axis < 3; ++axis) {
        const float value = obj.positions[3 * v + static_cast<std::uint32_t>(axis)];
        std::uint32_t raw;
        std::memcpy(&raw, &value, sizeof(raw));
        put(raw);
        ascii += " " + std::to_string(value);
      }
      ascii += "\n";
    }
    binary += std::string(2, '\0');
    ascii += "endloop\nendfacet\n";
  }
  ascii += "endsolid chassis\n";
  std::ofstream(dir / "chassis.stl", std::ios::binary) << binary;
  std::ofstream(dir / "chassis_ascii.STL") << ascii;
  const Mesh from_binary = LoadMesh((dir / "chassis.stl").string());
  const Mesh from_ascii = LoadMesh((dir / "chassis_ascii.STL").string());
  ASSERT_EQ(from_binary.triangle_count(), obj.triangle_count());
  ASSERT_EQ(from_ascii.triangle_count(), obj.triangle_count());
  for (int t = 0; t < obj.triangle_count(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = obj.indices[static_cast<size_t>(3 * t + c)];
      for (std::uint32_t axis = 0; axis < 3; ++axis) {
        const size_t at = static_cast<size_t>(3 * (3 * t + c)) + axis;
        EXPECT_EQ(from_binary.positions[at], obj.positions[3 * v + axis]);
        EXPECT_NEAR(from_ascii.positions[at], obj.positions[3 * v + axis], 1e-5);
      }
    }
  }
  std::ofstream(dir / "broken.stl") << "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nendloop\n";
  try {
    LoadMesh((dir / "broken.stl").string());
    FAIL() << "a facet of one vertex was read";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("broken.stl"), std::string::npos) << error.what();
  }
}

TEST(ModelCache, AFileIsReadOncePerProcessAndAgainWhenItChanges) {
  const std::string path = WriteUrdf("cached", DiffbotUrdf());
  const SharedRobotModel first = CachedRobotModel(path);
  EXPECT_EQ(CachedRobotModel(path).get(), first.get());
  std::ofstream(path) << Replace(DiffbotUrdf(), "<mu1>0.9</mu1>", "<mu1>0.5</mu1>")
                      << "<!-- longer -->";
  const SharedRobotModel second = CachedRobotModel(path);
  EXPECT_NE(second.get(), first.get());
  EXPECT_DOUBLE_EQ(first->wheel_friction, 0.9);
}

}  // namespace
}  // namespace formation
