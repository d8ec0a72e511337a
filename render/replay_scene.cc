#include "render/replay_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <unordered_map>

#include "common/number_format.h"
#include "core/reference_path.h"

namespace formation {
namespace {

constexpr double kPathSampleStep = 0.05;  // [s], as the frames sample the leader's path

std::string FloatArray(const std::vector<float>& values) {
  static_assert(sizeof(float) == 4, "float32");
  return JsonString(Base64(values.data(), values.size() * sizeof(float)));
}

std::string IndexArray(const std::vector<std::uint32_t>& values) {
  return JsonString(Base64(values.data(), values.size() * sizeof(std::uint32_t)));
}

void AppendKey(const std::string& key, std::string* out) {
  *out += JsonString(key);
  *out += ':';
}

void AppendNumberField(const std::string& key, double value, std::string* out) {
  AppendKey(key, out);
  // JSON has no NaN: a value the file cannot hold is null.
  if (std::isfinite(value)) {
    AppendNumber(value, out);
  } else {
    *out += "null";
  }
  *out += ',';
}

std::string MeshJson(const Mesh& mesh, int triangles) {
  const Mesh drawn = DecimatedMesh(mesh, triangles);
  std::string out = "{";
  AppendKey("positions", &out);
  out += FloatArray(drawn.positions) + ",";
  AppendKey("indices", &out);
  out += IndexArray(drawn.indices) + ",";
  AppendNumberField("source_triangles", mesh.triangle_count(), &out);
  AppendKey("triangles", &out);
  AppendNumber(drawn.triangle_count(), &out);
  return out + "}";
}

// Every `stride`-th sample and the last one.
std::vector<size_t> Kept(size_t samples, size_t stride) {
  std::vector<size_t> kept;
  for (size_t k = 0; k < samples; k += stride) kept.push_back(k);
  if (samples > 0 && kept.back() != samples - 1) kept.push_back(samples - 1);
  return kept;
}

}  // namespace

std::string Base64(const void* data, size_t size) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* bytes = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const unsigned n = (unsigned{bytes[i]} << 16) | (unsigned{bytes[i + 1]} << 8) | bytes[i + 2];
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += kAlphabet[(n >> 6) & 63];
    out += kAlphabet[n & 63];
  }
  if (i < size) {
    const bool two = i + 1 < size;
    const unsigned n = (unsigned{bytes[i]} << 16) | (two ? unsigned{bytes[i + 1]} << 8 : 0u);
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += two ? kAlphabet[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

Mesh DecimatedMesh(const Mesh& mesh, int triangles) {
  if (mesh.triangle_count() <= triangles || mesh.vertex_count() == 0) return mesh;
  float low[3] = {mesh.positions[0], mesh.positions[1], mesh.positions[2]};
  float high[3] = {low[0], low[1], low[2]};
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    low[i % 3] = std::min(low[i % 3], mesh.positions[i]);
    high[i % 3] = std::max(high[i % 3], mesh.positions[i]);
  }
  // Coarser grids until the merged mesh fits: each halving of the cells per axis keeps about a
  // quarter of a surface's triangles.
  for (int cells = 256; cells >= 2; cells /= 2) {
    std::unordered_map<std::uint64_t, std::uint32_t> merged;  // grid cell -> new vertex
    std::vector<std::uint32_t> remap(static_cast<size_t>(mesh.vertex_count()));
    std::vector<double> sums;  // x, y, z sums per new vertex, then its count
    for (size_t v = 0; v < remap.size(); ++v) {
      std::uint64_t key = 0;
      for (int axis = 0; axis < 3; ++axis) {
        const float extent = std::max(high[axis] - low[axis], 1e-9f);
        const auto cell = static_cast<std::uint64_t>(
            std::min(static_cast<float>(cells - 1),
                     std::floor((mesh.positions[3 * v + static_cast<size_t>(axis)] - low[axis]) /
                                extent * static_cast<float>(cells))));
        key = key * 1024 + cell;
      }
      const auto [it, fresh] = merged.emplace(key, static_cast<std::uint32_t>(sums.size() / 4));
      if (fresh) sums.insert(sums.end(), {0.0, 0.0, 0.0, 0.0});
      double* sum = &sums[4 * it->second];
      for (int axis = 0; axis < 3; ++axis)
        sum[axis] += mesh.positions[3 * v + static_cast<size_t>(axis)];
      sum[3] += 1.0;
      remap[v] = it->second;
    }
    Mesh out;
    for (size_t k = 0; k < sums.size(); k += 4) {
      for (int axis = 0; axis < 3; ++axis) {
        out.positions.push_back(
            static_cast<float>(sums[k + static_cast<size_t>(axis)] / sums[k + 3]));
      }
    }
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      const std::uint32_t a = remap[mesh.indices[t]], b = remap[mesh.indices[t + 1]],
                          c = remap[mesh.indices[t + 2]];
      if (a != b && b != c && a != c) out.indices.insert(out.indices.end(), {a, b, c});
    }
    if (out.triangle_count() <= triangles) return out;
  }
  // Even a 2×2×2 grid keeps too many (a limit below a dozen triangles): the mesh's box.
  return BoxMesh(high[0] - low[0], high[1] - low[1], high[2] - low[2]);
}

std::string ReplayJson(const Scene& scene, const std::vector<SharedRobotModel>& models,
                       const std::vector<ReplayRun>& runs, const ReplayBudget& budget) {
  const size_t robots = scene.robots.size();
  if (models.size() != robots) throw std::invalid_argument("ReplayJson: one model per robot");
  for (const ReplayRun& run : runs) {
    for (const FrameState& state : run.samples) {
      if (state.robots.size() != robots) {
        throw std::invalid_argument("ReplayJson: run " + run.name + " has another robot count");
      }
    }
  }
  std::string out = "{";
  AppendKey("scene", &out);
  out += JsonString(scene.name) + ",";
  AppendNumberField("duration", scene.time.duration, &out);
  AppendNumberField("dt", scene.time.dt, &out);

  // Models: each distinct one once, as the frames share meshes.
  std::map<const RobotModel*, int> model_index;
  std::vector<const RobotModel*> distinct;
  for (const SharedRobotModel& model : models) {
    if (model_index.emplace(model.get(), static_cast<int>(distinct.size())).second) {
      distinct.push_back(model.get());
    }
  }
  AppendKey("models", &out);
  out += "[";
  for (size_t m = 0; m < distinct.size(); ++m) {
    const RobotModel& model = *distinct[m];
    out += m ? ",{" : "{";
    AppendKey("name", &out);
    out += JsonString(model.name) + ",";
    AppendNumberField("wheel_radius", model.wheel_radius, &out);
    AppendNumberField("track", model.track, &out);
    // Rings sized for the 0.3 m diffbot shrink with a smaller robot, as in the frames.
    AppendNumberField("ring_scale", std::min(1.0, model.footprint_radius() / 0.3), &out);
    AppendNumberField("footprint_radius", model.footprint_radius(), &out);
    AppendKey("chassis", &out);
    out += MeshJson(model.chassis_visual, budget.mesh_triangles) + ",";
    // For crowds, where a software renderer's time goes into the triangles.
    AppendKey("crowd_chassis", &out);
    out += MeshJson(model.chassis_visual, budget.crowd_mesh_triangles) + ",";
    AppendKey("wheel", &out);
    out += MeshJson(model.wheel_mesh, budget.mesh_triangles) + "}";
  }
  out += "],";

  AppendKey("robots", &out);
  out += "[";
  for (size_t i = 0; i < robots; ++i) {
    const Rgba color = RobotColor(static_cast<int>(i));
    out += i ? ",{" : "{";
    AppendKey("name", &out);
    out += JsonString(scene.robots[i].name) + ",";
    AppendNumberField("model", model_index.at(models[i].get()), &out);
    AppendNumberField("follows", scene.robots[i].follows_index, &out);
    AppendKey("color", &out);
    out += "[";
    AppendNumber(color.r, &out);
    out += ",";
    AppendNumber(color.g, &out);
    out += ",";
    AppendNumber(color.b, &out);
    out += "]}";
  }
  out += "],";

  AppendKey("obstacles", &out);
  out += "[";
  for (size_t o = 0; o < scene.obstacles.size(); ++o) {
    const Obstacle& obstacle = scene.obstacles[o];
    const bool box = obstacle.shape == Obstacle::Shape::kBox;
    out += o ? ",{" : "{";
    AppendKey("shape", &out);
    out += box ? "\"box\"," : "\"cylinder\",";
    AppendNumberField("x", obstacle.x, &out);
    AppendNumberField("y", obstacle.y, &out);
    AppendNumberField("yaw", obstacle.yaw, &out);
    AppendNumberField("size_x", box ? obstacle.size_x : 2.0 * obstacle.radius, &out);
    AppendNumberField("size_y", box ? obstacle.size_y : 2.0 * obstacle.radius, &out);
    AppendKey("height", &out);
    AppendNumber(obstacle.height, &out);
    out += "}";
  }
  out += "],";

  // The leader's desired path over the whole run, from the scene's expressions.
  std::vector<float> path;
  const LeaderPath leader_path(scene);
  const long path_samples = std::lround(scene.time.duration / kPathSampleStep);
  for (long k = 0; k <= path_samples; ++k) {
    const TrackingTarget target = leader_path.At(static_cast<double>(k) * kPathSampleStep);
    if (!std::isfinite(target.x) || !std::isfinite(target.y)) continue;
    path.push_back(static_cast<float>(target.x));
    path.push_back(static_cast<float>(target.y));
  }
  AppendKey("path", &out);
  out += FloatArray(path) + ",";

  // One stride for all runs, so that a sample index means the same instant in each.
  size_t logged = 0;
  for (const ReplayRun& run : runs) logged += run.samples.size();
  const long robot_samples = static_cast<long>(logged * robots);
  const size_t stride =
      budget.robot_samples > 0 && robot_samples > budget.robot_samples
          ? static_cast<size_t>(std::ceil(static_cast<double>(robot_samples) /
                                          static_cast<double>(budget.robot_samples)))
          : 1;
  AppendNumberField("stride", static_cast<double>(stride), &out);
  AppendKey("runs", &out);
  out += "[";
  for (size_t r = 0; r < runs.size(); ++r) {
    const ReplayRun& run = runs[r];
    const std::vector<size_t> kept = Kept(run.samples.size(), stride);
    std::vector<float> t, pose, ref;
    t.reserve(kept.size());
    pose.reserve(kept.size() * robots * 3);
    for (const size_t k : kept) {
      const FrameState& state = run.samples[k];
      t.push_back(static_cast<float>(state.t));
      for (const RobotPose& robot : state.robots) {
        pose.insert(pose.end(), {static_cast<float>(robot.x), static_cast<float>(robot.y),
                                 static_cast<float>(robot.theta)});
        if (r == 0)
          ref.insert(ref.end(), {static_cast<float>(robot.x_ref), static_cast<float>(robot.y_ref)});
      }
    }
    out += r ? ",{" : "{";
    AppendKey("name", &out);
    out += JsonString(run.name) + ",";
    AppendKey("label", &out);
    out += JsonString(run.label) + ",";
    AppendNumberField("opacity", run.opacity, &out);
    AppendNumberField("lightness", run.lightness, &out);
    AppendNumberField("logged_samples", static_cast<double>(run.samples.size()), &out);
    AppendKey("t", &out);
    out += FloatArray(t) + ",";
    if (r == 0) {
      AppendKey("ref", &out);
      out += FloatArray(ref) + ",";
    }
    AppendKey("pose", &out);
    out += FloatArray(pose) + "}";
  }
  return out + "]}";
}

}  // namespace formation
