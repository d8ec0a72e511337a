#pragma once
// Stage 1 of rendering (like MuJoCo's mjv): from a scene and the robots' states, the list of
// what a frame shows — robot meshes with poses and colours, their shadows, the ground grid
// and axes, the leader's desired path, trails, desired positions, formation edges and text —
// plus the camera. Plain data, testable without GL; stage 2 (gl_rasterizer.h) turns it into
// pixels.

#include <Eigen/Dense>
#include <deque>
#include <string>
#include <vector>

#include "model/model_cache.h"
#include "scene/scene.h"

namespace formation {

/// Straight RGBA in [0, 1].
struct Rgba {
  float r = 0, g = 0, b = 0, a = 1;
};

/// A vertex of unlit geometry: position (world frame [m], or pixels for the overlay) and colour.
struct ColorVertex {
  float x = 0, y = 0, z = 0;
  Rgba color;
};

/// The meshes MeshDraw::mesh indexes (FrameScene::meshes()): a unit box and a unit cylinder,
/// which obstacles scale, then each distinct robot model's chassis and wheel.
constexpr int kUnitBoxMesh = 0;
constexpr int kUnitCylinderMesh = 1;

/// One mesh drawn with a pose.
struct MeshDraw {
  int mesh = 0;
  Eigen::Matrix4f model = Eigen::Matrix4f::Identity();  ///< mesh frame to world
  Rgba color;
  bool lit = true;  ///< false for shadows: flat colour
};

/// Everything one frame shows. Drawn in this order: meshes, shadows, triangles, lines, overlay.
struct DrawList {
  int width = 0;                                                  ///< [px]
  int height = 0;                                                 ///< [px]
  Eigen::Matrix4f view_projection = Eigen::Matrix4f::Identity();  ///< world to clip space
  Eigen::Vector3f light_direction{0, 0, 1};  ///< towards the light, world frame, unit
  Rgba background;
  std::vector<MeshDraw> meshes;
  std::vector<ColorVertex> triangles;  ///< world space, may be translucent
  std::vector<ColorVertex> lines;      ///< world space, pairs
  std::vector<ColorVertex> overlay;    ///< triangles in pixels from the top-left corner (text)
};

/// The three cameras.
enum class CameraKind { kTop, kChase, kFixed };

/// Parses "top", "chase" or "fixed"; throws InputError naming `option` otherwise.
CameraKind ParseCameraKind(const std::string& text, const std::string& option);
const char* CameraKindName(CameraKind kind);

/// How frames look.
struct RenderOptions {
  int width = 1280;  ///< [px]
  int height = 720;  ///< [px]
  CameraKind camera = CameraKind::kTop;
  double trail_seconds = 5.0;  ///< length of the trails [s]
};

/// What a frame needs of one robot at one instant.
struct RobotPose {
  double x = 0, y = 0, theta = 0;  ///< axle midpoint [m], heading [rad]
  double x_ref = 0, y_ref = 0;     ///< desired position [m]
};

/// One instant of one run.
struct FrameState {
  double t = 0.0;  ///< [s]
  std::vector<RobotPose> robots;
};

/// Another run of the same scene drawn translucent beside the main one (a comparison's
/// reference, or its further backends), and the one instant of it to draw.
struct GhostState {
  const FrameState* state = nullptr;
  std::string label;    ///< "ideal model", "ode"
  float alpha = 0.35f;  ///< the reference 0.35; further backends more opaque
  /// Towards white (> 0) or black (< 0), up to 1: which of several engines' ghosts is which.
  float lightness = 0.0f;
};

/// Builds DrawLists for a sequence of instants of one scene. It remembers what a sequence
/// needs across frames (trails, wheel angles, the smoothed camera), so it must see every
/// logged sample in order (Observe) and is asked for frames at some of them (Build).
class FrameScene {
 public:
  /// `models` gives each robot's meshes and dimensions (SceneRobotModels), one per robot.
  FrameScene(const Scene& scene, std::vector<SharedRobotModel> models,
             const RenderOptions& options);

  /// Takes one logged sample of the main run (and of the ghost runs drawn translucent, e.g. the
  /// ideal model beside physics; always the same runs in the same order); updates trails and
  /// wheel angles.
  void Observe(const FrameState& state, const std::vector<GhostState>& ghosts = {});
  /// The frame for the last observed sample; `label` names the run (the backend).
  DrawList Build(const std::string& label);

  /// The meshes MeshDraw::mesh refers to: kUnitBoxMesh, kUnitCylinderMesh, then each distinct
  /// model's chassis and wheel.
  const std::vector<const Mesh*>& meshes() const { return meshes_; }
  /// Robot `robot`'s chassis mesh in meshes(); its wheel is the next one.
  int chassis_mesh_of(int robot) const { return chassis_mesh_[static_cast<size_t>(robot)]; }

 private:
  struct Track {
    std::deque<std::pair<double, Eigen::Vector2f>> trail;  // (t [s], position [m])
    double wheel_left = 0.0, wheel_right = 0.0;            // rolled angle [rad]
    bool seen = false;
    RobotPose last;
  };
  void Advance(const FrameState& state, std::vector<Track>* tracks);
  void AddRobots(const FrameState& state, const std::vector<Track>& tracks, float alpha,
                 float lightness, DrawList* list) const;
  // One step of the camera clock: moves the smoothed view towards `state`.
  void AdvanceCamera(const FrameState& state);
  // World to clip space for `state` from the smoothed view.
  Eigen::Matrix4f Camera(const FrameState& state) const;

  std::vector<SharedRobotModel> models_;  // per robot
  std::vector<int> chassis_mesh_;         // per robot, into meshes_
  std::vector<float> ring_scale_;         // per robot, of its desired position's ring
  RenderOptions options_;
  Mesh unit_box_, unit_cylinder_;  // obstacles: 1 m edges, 1 m high, from the floor up
  std::vector<const Mesh*> meshes_;
  std::vector<Obstacle> obstacles_;
  std::vector<int> follows_;           // −1 for the leader
  std::vector<Eigen::Vector2f> path_;  // the leader's desired path, sampled
  Eigen::Vector3f fixed_eye_, fixed_target_;
  float fixed_fov_ = 45.0f;  // [deg]
  std::string scene_name_;
  FrameState current_;
  std::vector<FrameState> ghosts_;
  std::vector<std::string> ghost_labels_;
  std::vector<float> ghost_alphas_;
  std::vector<float> ghost_lightness_;
  std::vector<Track> tracks_;
  std::vector<std::vector<Track>> ghost_tracks_;  // per ghost run
  // Camera smoothing state.
  bool camera_started_ = false;
  long camera_steps_ = 0;  // steps of the camera clock taken
  Eigen::Vector2f view_centre_{0, 0};
  float view_half_height_ = 5.0f;  // [m], top camera
  float chase_heading_ = 0.0f;     // [rad]
};

/// The colour of robot `index` (the leader is 0).
Rgba RobotColor(int index);

}  // namespace formation
