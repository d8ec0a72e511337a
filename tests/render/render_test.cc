// The renderer: stage 1 without GL, then pixels from each GL context (OSMesa, EGL), then
// frame sequences.

#include <gtest/gtest.h>

#include <functional>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/error.h"
#include "core/obstacles.h"
#include "model/model_cache.h"
#include "render/frame_recorder.h"
#include "render/frame_scene.h"
#include "render/gl_rasterizer.h"
#include "render/png_writer.h"
#include "scene/scene_loader.h"

namespace formation {
namespace {

namespace fs = std::filesystem;

Scene TwoRobotScene() {
  return ParseScene(R"yaml(
name: render-test
time: {duration: 1.0, dt: 0.01, log_every: 0.01}
leader: {name: a, start: {x: 0, y: 0, v: 0, theta: 0}, path: {x: "0", y: "0"}}
followers:
  - {name: b, distance: 3, angle: 0, start: {x: -3, y: 0, v: 0, theta: 0}}
)yaml",
                    "render.yaml");
}

// Robot a at (2, 1), robot b at (-3, -1), both facing +x, both in their slots.
FrameState KnownState() {
  FrameState state;
  state.t = 0.0;
  state.robots = {{2.0, 1.0, 0.0, 2.0, 1.0}, {-3.0, -1.0, 0.0, -3.0, -1.0}};
  return state;
}

RenderOptions SmallTop() {
  RenderOptions options;
  options.width = 320;
  options.height = 240;
  options.camera = CameraKind::kTop;
  return options;
}

// Pixel (column, row from the top) of world point (x, y, z) under view_projection.
Eigen::Vector2f Project(const Eigen::Matrix4f& view_projection, float x, float y, float z,
                        int width, int height) {
  const Eigen::Vector4f clip = view_projection * Eigen::Vector4f(x, y, z, 1.0f);
  const float ndc_x = clip.x() / clip.w(), ndc_y = clip.y() / clip.w();
  return {(ndc_x + 1.0f) * 0.5f * static_cast<float>(width),
          (1.0f - ndc_y) * 0.5f * static_cast<float>(height)};
}

double ColorDistance(const std::uint8_t* pixel, const Rgba& color) {
  return std::abs(pixel[0] / 255.0 - color.r) + std::abs(pixel[1] / 255.0 - color.g) +
         std::abs(pixel[2] / 255.0 - color.b);
}

TEST(FrameScene, TopCameraKeepsEveryRobotInView) {
  const Scene scene = TwoRobotScene();
  FrameScene frames(scene, SceneRobotModels(scene), SmallTop());
  frames.Observe(KnownState());
  const DrawList list = frames.Build("ideal");
  EXPECT_EQ(list.width, 320);
  for (const RobotPose& pose : KnownState().robots) {
    const Eigen::Vector2f pixel = Project(list.view_projection, static_cast<float>(pose.x),
                                          static_cast<float>(pose.y), 0.2f, 320, 240);
    EXPECT_GT(pixel.x(), 10);
    EXPECT_LT(pixel.x(), 310);
    EXPECT_GT(pixel.y(), 10);
    EXPECT_LT(pixel.y(), 230);
  }
  // Robot meshes: a chassis and two wheels each, one chassis shadow each.
  EXPECT_EQ(list.meshes.size(), 2u * 4u);
  EXPECT_FALSE(list.overlay.empty());  // the time label
}

// A comparison of three backends: the main run solid, the reference faint, a further backend
// half translucent, each robot of each run drawn, the camera keeping all of them in view.
TEST(FrameScene, EveryGhostRunIsDrawnAtItsOwnTranslucency) {
  const Scene scene = TwoRobotScene();
  FrameScene frames(scene, SceneRobotModels(scene), SmallTop());
  FrameState reference = KnownState(), further = KnownState();
  for (RobotPose& pose : reference.robots) pose.x -= 1.0;
  for (RobotPose& pose : further.robots) pose.y += 1.0;
  frames.Observe(KnownState(),
                 {{&reference, "ideal model faint", 0.35f}, {&further, "ode half", 0.6f}});
  const DrawList list = frames.Build("bullet");
  // Three runs of two robots: a chassis and two wheels each; shadows under the main run only.
  ASSERT_EQ(list.meshes.size(), 2u * 4u + 2u * 2u * 3u);
  std::map<float, int> lit_by_alpha;
  for (const MeshDraw& draw : list.meshes) {
    if (draw.lit) ++lit_by_alpha[draw.color.a];
  }
  EXPECT_EQ(lit_by_alpha[1.0f], 6);  // the main run's chassis and wheels
  EXPECT_EQ(lit_by_alpha[0.35f], 6);
  EXPECT_EQ(lit_by_alpha[0.6f], 6);
  for (const FrameState* run : {&reference, &further}) {
    for (const RobotPose& pose : run->robots) {
      const Eigen::Vector2f pixel = Project(list.view_projection, static_cast<float>(pose.x),
                                            static_cast<float>(pose.y), 0.2f, 320, 240);
      EXPECT_GT(pixel.x(), 0);
      EXPECT_LT(pixel.x(), 320);
      EXPECT_GT(pixel.y(), 0);
      EXPECT_LT(pixel.y(), 240);
    }
  }
}

// Four backends: two engines' ghosts at one translucency, told apart by the second's darker
// colours (render says "ode half, mujoco dark").
TEST(FrameScene, ASecondEnginesGhostIsDrawnDarker) {
  const Scene scene = TwoRobotScene();
  FrameScene frames(scene, SceneRobotModels(scene), SmallTop());
  FrameState reference = KnownState(), half = KnownState(), dark = KnownState();
  frames.Observe(KnownState(), {{&reference, "ideal model faint", 0.35f},
                                {&half, "ode half", 0.6f},
                                {&dark, "mujoco dark", 0.6f, -0.45f}});
  const DrawList list = frames.Build("bullet");
  // The ghosts first, in order: per robot a chassis and two wheels; then the main run.
  ASSERT_EQ(list.meshes.size(), 3u * 2u * 3u + 2u * 4u);
  for (size_t robot = 0; robot < 2; ++robot) {
    const Rgba& of_half = list.meshes[6 + 3 * robot].color;
    const Rgba& of_dark = list.meshes[12 + 3 * robot].color;
    EXPECT_EQ(of_half.a, of_dark.a);
    EXPECT_NEAR(of_dark.r, 0.55f * of_half.r, 1e-6f);
    EXPECT_NEAR(of_dark.g, 0.55f * of_half.g, 1e-6f);
    EXPECT_NEAR(of_dark.b, 0.55f * of_half.b, 1e-6f);
    EXPECT_GT(of_half.r + of_half.g + of_half.b, 0.1f);  // a colour that can be darker
  }
}

TEST(FrameScene, ObstaclesAreDrawnWhereTheyStandAtTheirSize) {
  Scene scene = TwoRobotScene();
  Obstacle wall;
  wall.shape = Obstacle::Shape::kBox;
  wall.x = 1, wall.y = -1, wall.size_x = 0.4, wall.size_y = 2, wall.height = 0.5, wall.yaw = 0.3;
  Obstacle pillar;
  pillar.shape = Obstacle::Shape::kCylinder;
  pillar.x = -1, pillar.y = 1, pillar.radius = 0.3, pillar.height = 0.8;
  scene.obstacles = {wall, pillar};
  FrameScene frames(scene, SceneRobotModels(scene), SmallTop());
  frames.Observe(KnownState());
  const DrawList list = frames.Build("ideal");
  // After the robots' 8 meshes: each obstacle and its shadow.
  ASSERT_EQ(list.meshes.size(), 2u * 4u + 4u);
  std::vector<const MeshDraw*> drawn;
  for (const MeshDraw& draw : list.meshes) {
    if (draw.mesh <= kUnitCylinderMesh && draw.lit) drawn.push_back(&draw);
  }
  ASSERT_EQ(drawn.size(), 2u);
  const Mesh& box = *frames.meshes()[kUnitBoxMesh];
  const Mesh& cylinder = *frames.meshes()[kUnitCylinderMesh];
  // Every vertex of the drawn wall is within its footprint, and its top at the height.
  for (int v = 0; v < box.vertex_count(); ++v) {
    const Eigen::Vector4f p =
        drawn[0]->model * Eigen::Vector4f(box.positions[3 * v], box.positions[3 * v + 1],
                                          box.positions[3 * v + 2], 1.0f);
    EXPECT_NEAR(DistanceToObstacle(wall, p.x(), p.y()), 0.0, 1e-5);  // corners are on the edge
    EXPECT_TRUE(std::abs(p.z()) < 1e-6 || std::abs(p.z() - 0.5f) < 1e-6) << p.z();
  }
  for (int v = 0; v < cylinder.vertex_count(); ++v) {
    const Eigen::Vector4f p =
        drawn[1]->model * Eigen::Vector4f(cylinder.positions[3 * v], cylinder.positions[3 * v + 1],
                                          cylinder.positions[3 * v + 2], 1);
    EXPECT_LE(DistanceToObstacle(pillar, p.x(), p.y()), 1e-5);
    EXPECT_LE(p.z(), 0.8f + 1e-6f);
  }
}

TEST(FrameScene, UnknownCameraNameIsRefused) {
  EXPECT_THROW(ParseCameraKind("sideways", "--camera"), InputError);
  EXPECT_EQ(ParseCameraKind("chase", "--camera"), CameraKind::kChase);
}
// Pixels of `colour`'s hue (shading scales it, antialiasing blends edges) within `radius` px of
// `centre` and beyond it, leaving out those `skip` says.
std::pair<int, int> ColourPixels(const Image& image, const Rgba& colour,
                                 const Eigen::Vector2f& centre, float radius,
                                 const std::function<bool(int, int)>& skip = nullptr) {
  constexpr double kColourMatch = 0.35;
  int near = 0, far = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.at(x, y);
      const double sum = p[0] + p[1] + p[2];
      const double expected_sum = 255.0 * (colour.r + colour.g + colour.b);
      if (sum < 30) continue;
      const double scale = expected_sum / sum;
      const std::uint8_t shaded[3] = {static_cast<std::uint8_t>(std::min(255.0, p[0] * scale)),
                                      static_cast<std::uint8_t>(std::min(255.0, p[1] * scale)),
                                      static_cast<std::uint8_t>(std::min(255.0, p[2] * scale))};
      if (ColorDistance(shaded, colour) > kColourMatch || (skip && skip(x, y))) continue;
      const float distance =
          std::hypot(static_cast<float>(x) - centre.x(), static_cast<float>(y) - centre.y());
      (distance < radius ? near : far)++;
    }
  }
  return {near, far};
}

// Every pixel test runs in both contexts: the test machine has both (tools/setup.sh), so a
// missing one fails here rather than being skipped.
class Rendered : public ::testing::TestWithParam<GlBackend> {
 protected:
  void SetUp() override {
    scene_ = TwoRobotScene();
    frames_ = std::make_unique<FrameScene>(scene_, SceneRobotModels(scene_), SmallTop());
    frames_->Observe(KnownState());
    list_ = frames_->Build("ideal");
    rasterizer_ = std::make_unique<GlRasterizer>(320, 240, frames_->meshes(), GetParam());
    rasterizer_->Render(list_, &image_);
  }
  Scene scene_;
  std::unique_ptr<FrameScene> frames_;
  DrawList list_;
  std::unique_ptr<GlRasterizer> rasterizer_;
  Image image_;
};

INSTANTIATE_TEST_SUITE_P(Contexts, Rendered, ::testing::Values(GlBackend::kOsMesa, GlBackend::kEgl),
                         [](const ::testing::TestParamInfo<GlBackend>& param) {
                           return std::string(GlBackendName(param.param));
                         });

TEST_P(Rendered, AContextRendersHeadless) {
  EXPECT_EQ(image_.width, 320);
  EXPECT_EQ(image_.height, 240);
  EXPECT_EQ(image_.rgba.size(), 320u * 240u * 4u);
  EXPECT_EQ(rasterizer_->backend(), GetParam());
  EXPECT_NE(rasterizer_->description().find("OpenGL"), std::string::npos);
  EXPECT_EQ(rasterizer_->description().rfind(GlBackendName(GetParam()), 0), 0u)
      << rasterizer_->description();
}

TEST_P(Rendered, EachRobotsColourIsAtItsProjectedPositionAndNowhereFar) {
  constexpr float kNear = 30.0f;         // [px] a robot is ~0.46 m, ~20 px here
  for (int i = 0; i < 2; ++i) {
    const RobotPose pose = KnownState().robots[i];
    // The chassis middle is 6 cm behind the axle.
    const Eigen::Vector2f centre =
        Project(list_.view_projection, static_cast<float>(pose.x) - 0.06f,
                static_cast<float>(pose.y), 0.2f, 320, 240);
    // Shading scales the colour: compare hue by normalising.
    Rgba colour = RobotColor(i);
    // The world axes are drawn red, green and blue from the origin; the red one shares the
    // leader's hue, so pixels on it do not count.
    const Eigen::Vector2f origin = Project(list_.view_projection, 0, 0, 0, 320, 240);
    const Eigen::Vector2f x_end = Project(list_.view_projection, 2, 0, 0, 320, 240);
    const auto on_axis = [&](int x, int y) {
      return std::abs(static_cast<float>(y) - origin.y()) < 4.0f &&
             static_cast<float>(x) > origin.x() - 4.0f && static_cast<float>(x) < x_end.x() + 4.0f;
    };
    const auto [near, far] = ColourPixels(image_, colour, centre, kNear, on_axis);
    EXPECT_GT(near, 50) << "robot " << i;
    EXPECT_EQ(far, 0) << "robot " << i;
  }
}

// Robot b on a TurtleBot3 Burger beside robot a on the diffbot: b is drawn as the Burger (a
// fifth of the diffbot's plan area), a as before, to the pixel.
TEST_P(Rendered, AMixedFormationDrawsEachRobotAsItself) {
  Scene mixed = TwoRobotScene();
  mixed.robots[1].model =
      FORMATION_SOURCE_DIR "/models/turtlebot3_burger/turtlebot3_burger.urdf";
  FrameScene frames(mixed, SceneRobotModels(mixed), SmallTop());
  frames.Observe(KnownState());
  const DrawList list = frames.Build("ideal");
  ASSERT_EQ(frames.meshes().size(), 2u + 2u * 2u);  // two primitives, two models
  EXPECT_NE(frames.chassis_mesh_of(0), frames.chassis_mesh_of(1));
  GlRasterizer rasterizer(320, 240, frames.meshes(), GetParam());
  Image image;
  rasterizer.Render(list, &image);
  const auto centre = [&](int i) {
    const RobotPose pose = KnownState().robots[static_cast<size_t>(i)];
    return Project(list.view_projection, static_cast<float>(pose.x),
                   static_cast<float>(pose.y), 0.1f, 320, 240);
  };
  const int diffbot_b = ColourPixels(image_, RobotColor(1), centre(1), 30.0f).first;
  const int burger_b = ColourPixels(image, RobotColor(1), centre(1), 30.0f).first;
  EXPECT_GT(burger_b, 5);
  EXPECT_LT(burger_b, diffbot_b / 3) << "diffbot " << diffbot_b << " px";
  EXPECT_EQ(ColourPixels(image, RobotColor(0), centre(0), 30.0f).first,
            ColourPixels(image_, RobotColor(0), centre(0), 30.0f).first);
}

TEST_P(Rendered, GroundGridLinesAreWhereTheyShouldBe) {
  // The grid line x = 0 crosses the frame; halfway between two lines there is background.
  const Eigen::Vector2f on_line = Project(list_.view_projection, 0.0f, -2.5f, 0.0f, 320, 240);
  const Eigen::Vector2f between = Project(list_.view_projection, 0.5f, -2.5f, 0.0f, 320, 240);
  const auto darkness = [&](const Eigen::Vector2f& pixel) {
    const std::uint8_t* p = image_.at(static_cast<int>(std::lround(pixel.x())),
                                      static_cast<int>(std::lround(pixel.y())));
    return 3 * 255 - (p[0] + p[1] + p[2]);
  };
  EXPECT_GT(darkness(on_line), darkness(between) + 20);
}

TEST_P(Rendered, TheSameStateTwiceGivesIdenticalPixels) {
  Image again;
  rasterizer_->Render(list_, &again);
  EXPECT_EQ(again.rgba, image_.rgba);
}

TEST(GlContexts, OsMesaAndEglDrawTheSamePixels) {
  const Scene scene = TwoRobotScene();
  FrameScene frames(scene, SceneRobotModels(scene), SmallTop());
  frames.Observe(KnownState());
  const DrawList list = frames.Build("ideal");
  // Both alive at once, drawing in turns: each Render makes its own context current.
  GlRasterizer osmesa(320, 240, frames.meshes(), GlBackend::kOsMesa);
  GlRasterizer egl(320, 240, frames.meshes(), GlBackend::kEgl);
  Image a, b, a_again;
  osmesa.Render(list, &a);
  egl.Render(list, &b);
  osmesa.Render(list, &a_again);
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  // The same Mesa rasterises both, so the pixels are equal, not merely close; a frame with
  // no robot in it would be equal too, hence the count of robot-coloured pixels.
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_EQ(a.rgba, a_again.rgba);
  int leader_pixels = 0;
  for (size_t p = 0; p < b.rgba.size(); p += 4) {
    if (b.rgba[p] > 2 * b.rgba[p + 1] && b.rgba[p] > 2 * b.rgba[p + 2] && b.rgba[p] > 100) {
      ++leader_pixels;
    }
  }
  EXPECT_GT(leader_pixels, 50);
}

TEST(GlContexts, AutoPrefersOsMesaAndNamesAreParsed) {
  const std::vector<const Mesh*> none;
  EXPECT_EQ(GlRasterizer(16, 16, none).backend(), GlBackend::kOsMesa);
  EXPECT_EQ(ParseGlBackend("egl", "--gl"), GlBackend::kEgl);
  EXPECT_EQ(ParseGlBackend("auto", "--gl"), GlBackend::kAuto);
  try {
    ParseGlBackend("vulkan", "--gl");
    ADD_FAILURE() << "vulkan accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("--gl vulkan"), std::string::npos);
  }
}

TEST(PngWriter, FramesAreWrittenWholeOrReported) {
  Image image;
  image.width = image.height = 16;
  image.rgba.assign(16 * 16 * 4, 200);
  const std::vector<unsigned char> png = EncodePng(image, true);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png[1], 'P');
  EXPECT_NE(WriteFileWhole("/dev/full/frame.png", png), "");
  PngWriterPool pool(1, true);
  EXPECT_TRUE(pool.Write(image, (fs::path(::testing::TempDir()) / "one.png").string()));
  EXPECT_TRUE(pool.Finish());
  EXPECT_TRUE(fs::exists(fs::path(::testing::TempDir()) / "one.png"));
  EXPECT_FALSE(fs::exists(fs::path(::testing::TempDir()) / "one.png.tmp"));
}

TEST(FrameRecorder, UnwritableDirectoryIsRefusedBeforeAnyFrame) {
  FrameSequenceOptions options;
  options.render = SmallTop();
  options.directory = "/proc/formation_frames";
  EXPECT_THROW(FrameRecorder(TwoRobotScene(), options, "ideal"), InputError);
}

}  // namespace
}  // namespace formation
