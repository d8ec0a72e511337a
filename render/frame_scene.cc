#include "render/frame_scene.h"

// stb_easy_font is a header of static C functions: quiet what our warnings say about it.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wfloat-conversion"
#include <stb/stb_easy_font.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <utility>

#include "common/error.h"
#include "core/reference_path.h"

namespace formation {
namespace {

// Camera smoothing per frame: the top view zooms out at once and in slowly, so robots never
// leave the frame and the view does not pump; the chase camera turns with the leader but
// does not spin with the violent start of some scenes.
// The cameras follow the formation smoothly, moving these fractions of the way at each step
// of a fixed kCameraRate clock of the observed samples: a frame shows the same view whatever
// the frame rate it was rendered at (a strip of a few frames as a 30 fps video).
constexpr double kCameraRate = 30.0;  // [steps/s]
constexpr float kZoomInRate = 0.05f;
constexpr float kPanRate = 0.2f;
constexpr float kChaseTurnRate = 0.08f;
constexpr float kTopMargin = 1.25f;         // view extent over the formation's extent
constexpr float kMinimumHalfHeight = 3.0f;  // [m]
constexpr double kPathSampleStep = 0.05;    // [s]
constexpr float kGroundLift = 0.002f;       // [m] lines and markers sit just above the floor

Eigen::Matrix4f LookAt(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                       const Eigen::Vector3f& up) {
  const Eigen::Vector3f f = (target - eye).normalized();
  const Eigen::Vector3f s = f.cross(up).normalized();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();
  view.block<1, 3>(0, 0) = s.transpose();
  view.block<1, 3>(1, 0) = u.transpose();
  view.block<1, 3>(2, 0) = -f.transpose();
  view(0, 3) = -s.dot(eye);
  view(1, 3) = -u.dot(eye);
  view(2, 3) = f.dot(eye);
  return view;
}

Eigen::Matrix4f Perspective(float fov_degrees, float aspect, float near, float far) {
  const float f = 1.0f / std::tan(0.5f * fov_degrees * static_cast<float>(M_PI) / 180.0f);
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  p(0, 0) = f / aspect;
  p(1, 1) = f;
  p(2, 2) = (far + near) / (near - far);
  p(2, 3) = 2.0f * far * near / (near - far);
  p(3, 2) = -1.0f;
  return p;
}

Eigen::Matrix4f Ortho(float half_width, float half_height, float near, float far) {
  Eigen::Matrix4f p = Eigen::Matrix4f::Identity();
  p(0, 0) = 1.0f / half_width;
  p(1, 1) = 1.0f / half_height;
  p(2, 2) = -2.0f / (far - near);
  p(2, 3) = -(far + near) / (far - near);
  return p;
}

// Pose of a planar robot part: rotation about z by θ, then translation.
Eigen::Matrix4f PlanarPose(double x, double y, double z, double theta) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  const float c = static_cast<float>(std::cos(theta)), s = static_cast<float>(std::sin(theta));
  m(0, 0) = c, m(0, 1) = -s, m(1, 0) = s, m(1, 1) = c;
  m(0, 3) = static_cast<float>(x), m(1, 3) = static_cast<float>(y), m(2, 3) = static_cast<float>(z);
  return m;
}

Eigen::Matrix4f RotationY(double angle) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  const float c = static_cast<float>(std::cos(angle)), s = static_cast<float>(std::sin(angle));
  m(0, 0) = c, m(0, 2) = s, m(2, 0) = -s, m(2, 2) = c;
  return m;
}

// Projects onto the floor z = kGroundLift along `light` (towards the light): a planar shadow.
Eigen::Matrix4f ShadowProjection(const Eigen::Vector3f& light) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m(0, 2) = -light.x() / light.z();
  m(1, 2) = -light.y() / light.z();
  m(2, 2) = 0.0f;
  m(2, 3) = kGroundLift;
  return m;
}

void AddLine(DrawList* list, const Eigen::Vector3f& a, const Eigen::Vector3f& b, Rgba color) {
  list->lines.push_back({a.x(), a.y(), a.z(), color});
  list->lines.push_back({b.x(), b.y(), b.z(), color});
}

// A flat ring (or disc when inner = 0) on the floor.
void AddRing(DrawList* list, float x, float y, float inner, float outer, Rgba color) {
  constexpr int kSegments = 24;
  for (int k = 0; k < kSegments; ++k) {
    const float a0 = 2.0f * static_cast<float>(M_PI) * static_cast<float>(k) / kSegments;
    const float a1 = 2.0f * static_cast<float>(M_PI) * static_cast<float>(k + 1) / kSegments;
    const ColorVertex i0{x + inner * std::cos(a0), y + inner * std::sin(a0), kGroundLift, color};
    const ColorVertex i1{x + inner * std::cos(a1), y + inner * std::sin(a1), kGroundLift, color};
    const ColorVertex o0{x + outer * std::cos(a0), y + outer * std::sin(a0), kGroundLift, color};
    const ColorVertex o1{x + outer * std::cos(a1), y + outer * std::sin(a1), kGroundLift, color};
    list->triangles.insert(list->triangles.end(), {i0, o0, o1, i0, o1, i1});
  }
}

void AddText(DrawList* list, float x, float y, float scale, const std::string& text, Rgba color) {
  // stb_easy_font: quads of 4 vertices (x, y, z, packed colour), 16 bytes each.
  std::vector<char> buffer(text.size() * 300 + 1024);
  std::string copy = text;
  const int quads = stb_easy_font_print(0, 0, copy.data(), nullptr, buffer.data(),
                                        static_cast<int>(buffer.size()));
  const float* v = reinterpret_cast<const float*>(buffer.data());
  for (int q = 0; q < quads; ++q) {
    ColorVertex corner[4];
    for (int c = 0; c < 4; ++c) {
      corner[c] = {x + scale * v[(4 * q + c) * 4], y + scale * v[(4 * q + c) * 4 + 1], 0, color};
    }
    list->overlay.insert(list->overlay.end(),
                         {corner[0], corner[1], corner[2], corner[0], corner[2], corner[3]});
  }
}

}  // namespace

CameraKind ParseCameraKind(const std::string& text, const std::string& option) {
  if (text == "top") return CameraKind::kTop;
  if (text == "chase") return CameraKind::kChase;
  if (text == "fixed") return CameraKind::kFixed;
  throw InputError(option + " " + text + ": unknown camera; choose top, chase or fixed");
}

const char* CameraKindName(CameraKind kind) {
  switch (kind) {
    case CameraKind::kTop:
      return "top";
    case CameraKind::kChase:
      return "chase";
    case CameraKind::kFixed:
      return "fixed";
  }
  return "?";
}

namespace {

// Obstacles stand on the floor: primitives of unit size, lifted onto it.
Mesh OnTheFloor(Mesh mesh) {
  for (size_t i = 2; i < mesh.positions.size(); i += 3) mesh.positions[i] += 0.5f;
  return mesh;
}

}  // namespace

Rgba RobotColor(int index) {
  static const Rgba kPalette[] = {{0.90f, 0.22f, 0.17f, 1}, {0.15f, 0.45f, 0.85f, 1},
                                  {0.20f, 0.68f, 0.30f, 1}, {0.95f, 0.60f, 0.10f, 1},
                                  {0.55f, 0.30f, 0.75f, 1}, {0.10f, 0.70f, 0.75f, 1},
                                  {0.85f, 0.40f, 0.65f, 1}, {0.55f, 0.55f, 0.15f, 1},
                                  {0.45f, 0.30f, 0.20f, 1}, {0.35f, 0.35f, 0.40f, 1}};
  return kPalette[index % 10];
}

FrameScene::FrameScene(const Scene& scene, std::vector<SharedRobotModel> models,
                       const RenderOptions& options)
    : models_(std::move(models)),
      options_(options),
      unit_box_(OnTheFloor(BoxMesh(1, 1, 1))),
      unit_cylinder_(OnTheFloor(CylinderMesh(1, 1))),
      obstacles_(scene.obstacles),
      scene_name_(scene.name) {
  if (models_.size() != scene.robots.size()) {
    throw std::invalid_argument("FrameScene: one model per robot");
  }
  meshes_ = {&unit_box_, &unit_cylinder_};
  // Robots sharing a model share its meshes. Rings sized for the 0.3 m diffbot shrink with a
  // smaller robot, so as not to hide it.
  std::map<const RobotModel*, std::pair<int, float>> drawn;  // first mesh, ring scale
  for (const SharedRobotModel& model : models_) {
    auto it = drawn.find(model.get());
    if (it == drawn.end()) {
      const auto scale = static_cast<float>(std::min(1.0, model->footprint_radius() / 0.3));
      it = drawn.emplace(model.get(), std::pair{static_cast<int>(meshes_.size()), scale}).first;
      meshes_.push_back(&model->chassis_visual);
      meshes_.push_back(&model->wheel_mesh);
    }
    chassis_mesh_.push_back(it->second.first);
    ring_scale_.push_back(it->second.second);
  }
  for (const RobotSpec& robot : scene.robots) {
    follows_.push_back(robot.follows_index);
  }
  // The leader's desired path over the whole run, from the scene's expressions.
  const LeaderPath path(scene);
  const long samples = std::lround(scene.time.duration / kPathSampleStep);
  Eigen::Vector2f low(1e9f, 1e9f), high(-1e9f, -1e9f);
  for (long k = 0; k <= samples; ++k) {
    const TrackingTarget target = path.At(static_cast<double>(k) * kPathSampleStep);
    if (!std::isfinite(target.x) || !std::isfinite(target.y)) continue;
    const Eigen::Vector2f p(static_cast<float>(target.x), static_cast<float>(target.y));
    path_.push_back(p);
    low = low.cwiseMin(p), high = high.cwiseMax(p);
  }
  // The fixed camera: the scene's, or one looking at the path from its south-west.
  const RenderCameraConfig& fixed = scene.render_camera;
  if (fixed.given) {
    fixed_eye_ = Eigen::Vector3d(fixed.eye[0], fixed.eye[1], fixed.eye[2]).cast<float>();
    fixed_target_ =
        Eigen::Vector3d(fixed.target[0], fixed.target[1], fixed.target[2]).cast<float>();
    fixed_fov_ = static_cast<float>(fixed.fov);
  } else {
    if (path_.empty()) low = high = Eigen::Vector2f::Zero();
    const Eigen::Vector2f centre = 0.5f * (low + high);
    const float span = std::max(6.0f, (high - low).norm());
    fixed_target_ = Eigen::Vector3f(centre.x(), centre.y(), 0.0f);
    fixed_eye_ = fixed_target_ + Eigen::Vector3f(-0.35f * span, -0.9f * span, 0.7f * span);
  }
  tracks_.resize(scene.robots.size());
}

void FrameScene::Advance(const FrameState& state, std::vector<Track>* tracks) {
  for (size_t i = 0; i < state.robots.size(); ++i) {
    const double half_track = 0.5 * models_[i]->track, r = models_[i]->wheel_radius;
    Track& track = (*tracks)[i];
    const RobotPose& pose = state.robots[i];
    if (track.seen) {
      // Each wheel rolls by its contact point's displacement along the heading.
      const double c = std::cos(pose.theta), s = std::sin(pose.theta);
      const double c0 = std::cos(track.last.theta), s0 = std::sin(track.last.theta);
      for (const double side : {1.0, -1.0}) {
        const double dx =
            (pose.x - side * half_track * s) - (track.last.x - side * half_track * s0);
        const double dy =
            (pose.y + side * half_track * c) - (track.last.y + side * half_track * c0);
        (side > 0 ? track.wheel_left : track.wheel_right) += (dx * c + dy * s) / r;
      }
    }
    track.seen = true;
    track.last = pose;
    track.trail.push_back({state.t, {static_cast<float>(pose.x), static_cast<float>(pose.y)}});
    while (track.trail.front().first < state.t - options_.trail_seconds) track.trail.pop_front();
  }
}

void FrameScene::Observe(const FrameState& state, const std::vector<GhostState>& ghosts) {
  current_ = state;
  Advance(state, &tracks_);
  ghosts_.resize(ghosts.size());
  ghost_labels_.resize(ghosts.size());
  ghost_alphas_.resize(ghosts.size());
  ghost_lightness_.resize(ghosts.size());
  ghost_tracks_.resize(ghosts.size(), std::vector<Track>(tracks_.size()));
  for (size_t g = 0; g < ghosts.size(); ++g) {
    ghosts_[g] = *ghosts[g].state;
    ghost_labels_[g] = ghosts[g].label;
    ghost_alphas_[g] = ghosts[g].alpha;
    ghost_lightness_[g] = ghosts[g].lightness;
    Advance(ghosts_[g], &ghost_tracks_[g]);
  }
  // Once per step of the camera clock passed (log intervals may hold several).
  constexpr double kSlack = 1e-9;  // [s] sample times are written as k·dt
  while (state.t + kSlack >= static_cast<double>(camera_steps_) / kCameraRate) {
    AdvanceCamera(state);
    ++camera_steps_;
  }
}

void FrameScene::AdvanceCamera(const FrameState& state) {
  const float aspect = static_cast<float>(options_.width) / static_cast<float>(options_.height);
  switch (options_.camera) {
    case CameraKind::kTop: {
      Eigen::Vector2f low(1e9f, 1e9f), high(-1e9f, -1e9f);
      std::vector<RobotPose> shown = state.robots;
      for (const FrameState& ghost : ghosts_) {
        shown.insert(shown.end(), ghost.robots.begin(), ghost.robots.end());
      }
      for (const RobotPose& pose : shown) {
        for (const Eigen::Vector2f& p :
             {Eigen::Vector2f(static_cast<float>(pose.x), static_cast<float>(pose.y)),
              Eigen::Vector2f(static_cast<float>(pose.x_ref), static_cast<float>(pose.y_ref))}) {
          if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
          low = low.cwiseMin(p), high = high.cwiseMax(p);
        }
      }
      const Eigen::Vector2f centre = 0.5f * (low + high);
      const Eigen::Vector2f extent = 0.5f * (high - low);
      const float wanted = std::max({kMinimumHalfHeight, kTopMargin * extent.y() + 0.6f,
                                     (kTopMargin * extent.x() + 0.6f) / aspect});
      if (!camera_started_) {
        view_centre_ = centre, view_half_height_ = wanted;
      } else {
        view_centre_ += kPanRate * (centre - view_centre_);
        // Zoom out at once so nothing leaves the frame; zoom in slowly.
        view_half_height_ = wanted > view_half_height_
                                ? wanted
                                : view_half_height_ + kZoomInRate * (wanted - view_half_height_);
        // Panning lags: widen the view until the whole formation is inside it.
        const Eigen::Vector2f off = (centre - view_centre_).cwiseAbs();
        view_half_height_ =
            std::max({view_half_height_, wanted + off.y(), wanted + off.x() / aspect});
      }
      break;
    }
    case CameraKind::kChase: {
      const float heading = static_cast<float>(state.robots[0].theta);
      if (!camera_started_) chase_heading_ = heading;
      chase_heading_ += kChaseTurnRate * (heading - chase_heading_);
      break;
    }
    case CameraKind::kFixed:
      break;
  }
  camera_started_ = true;
}

Eigen::Matrix4f FrameScene::Camera(const FrameState& state) const {
  const float aspect = static_cast<float>(options_.width) / static_cast<float>(options_.height);
  const RobotPose& leader = state.robots[0];
  switch (options_.camera) {
    case CameraKind::kTop: {
      const Eigen::Vector3f eye(view_centre_.x(), view_centre_.y(), 50.0f);
      return Ortho(view_half_height_ * aspect, view_half_height_, 1.0f, 100.0f) *
             LookAt(eye, Eigen::Vector3f(view_centre_.x(), view_centre_.y(), 0.0f),
                    Eigen::Vector3f(0, 1, 0));
    }
    case CameraKind::kChase: {
      const Eigen::Vector3f forward(std::cos(chase_heading_), std::sin(chase_heading_), 0.0f);
      const Eigen::Vector3f at(static_cast<float>(leader.x), static_cast<float>(leader.y), 0.0f);
      const Eigen::Vector3f eye = at - 4.0f * forward + Eigen::Vector3f(0, 0, 2.6f);
      return Perspective(55.0f, aspect, 0.1f, 200.0f) *
             LookAt(eye, at + 1.5f * forward, Eigen::Vector3f(0, 0, 1));
    }
    case CameraKind::kFixed:
      return Perspective(fixed_fov_, aspect, 0.1f, 500.0f) *
             LookAt(fixed_eye_, fixed_target_, Eigen::Vector3f(0, 0, 1));
  }
  return Eigen::Matrix4f::Identity();
}

void FrameScene::AddRobots(const FrameState& state, const std::vector<Track>& tracks, float alpha,
                           float lightness, DrawList* list) const {
  const Eigen::Matrix4f shadow = ShadowProjection(list->light_direction);
  for (size_t i = 0; i < state.robots.size(); ++i) {
    const RobotModel& model = *models_[i];
    const double r = model.wheel_radius;
    const int chassis = chassis_mesh_[i], wheel = chassis + 1;
    const RobotPose& pose = state.robots[i];
    Rgba color = RobotColor(static_cast<int>(i));
    const float towards = lightness > 0.0f ? 1.0f : 0.0f,
                share = std::min(std::abs(lightness), 1.0f);
    color.r += share * (towards - color.r);
    color.g += share * (towards - color.g);
    color.b += share * (towards - color.b);
    color.a = alpha;
    // The chassis frame is at the axle midpoint at wheel-centre height.
    const Eigen::Matrix4f body = PlanarPose(pose.x, pose.y, r, pose.theta);
    list->meshes.push_back({chassis, body, color, true});
    const Rgba tyre{0.12f, 0.12f, 0.12f, alpha};
    for (const double side : {1.0, -1.0}) {
      Eigen::Matrix4f offset = Eigen::Matrix4f::Identity();
      offset(1, 3) = static_cast<float>(side * 0.5 * model.track);
      const double angle = side > 0 ? tracks[i].wheel_left : tracks[i].wheel_right;
      list->meshes.push_back({wheel, body * offset * RotationY(angle), tyre, true});
    }
    if (alpha >= 1.0f) {
      const Rgba shade{0, 0, 0, 0.28f};
      list->meshes.push_back({chassis, shadow * body, shade, false});
    }
    // Trail.
    Rgba trail = color;
    trail.a = 0.55f * alpha;
    const auto& points = tracks[i].trail;
    for (size_t k = 1; k < points.size(); ++k) {
      const Eigen::Vector2f& a = points[k - 1].second;
      const Eigen::Vector2f& b = points[k].second;
      AddLine(list, {a.x(), a.y(), kGroundLift}, {b.x(), b.y(), kGroundLift}, trail);
    }
    // Desired position (a ring) and the formation edge to the robot followed.
    if (follows_[i] >= 0 && std::isfinite(pose.x_ref) && std::isfinite(pose.y_ref)) {
      Rgba ring = color;
      ring.a = 0.8f * alpha;
      AddRing(list, static_cast<float>(pose.x_ref), static_cast<float>(pose.y_ref),
              0.14f * ring_scale_[i], 0.2f * ring_scale_[i], ring);
      const RobotPose& followed = state.robots[follows_[i]];
      AddLine(list, {static_cast<float>(pose.x), static_cast<float>(pose.y), 0.25f},
              {static_cast<float>(followed.x), static_cast<float>(followed.y), 0.25f},
              {0.25f, 0.25f, 0.25f, 0.7f * alpha});
    }
  }
  // The leader: a gold ring around it.
  const RobotPose& leader = state.robots[0];
  AddRing(list, static_cast<float>(leader.x), static_cast<float>(leader.y), 0.36f, 0.44f,
          {0.95f, 0.75f, 0.1f, 0.9f * alpha});
}

DrawList FrameScene::Build(const std::string& label) {
  DrawList list;
  list.width = options_.width;
  list.height = options_.height;
  list.background = {0.82f, 0.87f, 0.92f, 1};
  list.light_direction = Eigen::Vector3f(-0.35f, -0.5f, 1.0f).normalized();
  list.view_projection = Camera(current_);

  // Floor: a square of grid lines around the formation, 1 m apart, and the axes.
  const float cx = std::round(static_cast<float>(current_.robots[0].x));
  const float cy = std::round(static_cast<float>(current_.robots[0].y));
  const float reach =
      std::max(30.0f, 2.5f * view_half_height_ * static_cast<float>(options_.width) /
                          static_cast<float>(options_.height));
  const int lines = static_cast<int>(reach);
  const Rgba grid{0.55f, 0.6f, 0.65f, 0.6f};
  const float floor_z = 0.5f * kGroundLift;
  for (int k = -lines; k <= lines; ++k) {
    const float x = cx + static_cast<float>(k), y = cy + static_cast<float>(k);
    AddLine(&list, {x, cy - reach, floor_z}, {x, cy + reach, floor_z}, grid);
    AddLine(&list, {cx - reach, y, floor_z}, {cx + reach, y, floor_z}, grid);
  }
  AddLine(&list, {0, 0, kGroundLift}, {2, 0, kGroundLift}, {0.85f, 0.1f, 0.1f, 1});
  AddLine(&list, {0, 0, kGroundLift}, {0, 2, kGroundLift}, {0.1f, 0.6f, 0.1f, 1});
  AddLine(&list, {0, 0, 0}, {0, 0, 2}, {0.1f, 0.2f, 0.9f, 1});
  // Obstacles: lit, stone grey, with their shadows.
  const Eigen::Matrix4f shadow = ShadowProjection(list.light_direction);
  for (const Obstacle& obstacle : obstacles_) {
    const bool box = obstacle.shape == Obstacle::Shape::kBox;
    Eigen::Matrix4f scale = Eigen::Matrix4f::Identity();
    scale(0, 0) = static_cast<float>(box ? obstacle.size_x : obstacle.radius);
    scale(1, 1) = static_cast<float>(box ? obstacle.size_y : obstacle.radius);
    scale(2, 2) = static_cast<float>(obstacle.height);
    const Eigen::Matrix4f pose = PlanarPose(obstacle.x, obstacle.y, 0.0, obstacle.yaw) * scale;
    list.meshes.push_back(
        {box ? kUnitBoxMesh : kUnitCylinderMesh, pose, {0.62f, 0.58f, 0.52f, 1}, true});
    list.meshes.push_back(
        {box ? kUnitBoxMesh : kUnitCylinderMesh, shadow * pose, {0, 0, 0, 0.28f}, false});
  }
  // The leader's desired path.
  for (size_t k = 1; k < path_.size(); ++k) {
    AddLine(&list, {path_[k - 1].x(), path_[k - 1].y(), kGroundLift},
            {path_[k].x(), path_[k].y(), kGroundLift}, {0.1f, 0.1f, 0.1f, 0.8f});
  }
  for (size_t g = 0; g < ghosts_.size(); ++g) {
    AddRobots(ghosts_[g], ghost_tracks_[g], ghost_alphas_[g], ghost_lightness_[g], &list);
  }
  AddRobots(current_, tracks_, 1.0f, 0.0f, &list);

  char text[160];
  std::snprintf(text, sizeof(text), "t = %6.2f s   %s   %s", current_.t, label.c_str(),
                scene_name_.c_str());
  AddText(&list, 16, 14, 2.5f, text, {0.05f, 0.05f, 0.05f, 1});
  std::string translucent;
  for (const std::string& ghost : ghost_labels_)
    translucent += (translucent.empty() ? "" : ", ") + ghost;
  std::snprintf(text, sizeof(text), "camera: %s%s", CameraKindName(options_.camera),
                translucent.empty() ? "" : ("   (translucent: " + translucent + ")").c_str());
  AddText(&list, 16, static_cast<float>(options_.height) - 34, 2.0f, text,
          {0.15f, 0.15f, 0.15f, 1});
  return list;
}

}  // namespace formation
