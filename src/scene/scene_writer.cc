#include <cmath>
#include <string>

#include "common/number_format.h"
#include "formation/built_in_backend_keys.h"
#include "input/yaml_tree.h"
#include "scene/law_schema.h"
#include "scene/scene_loader.h"

namespace formation {

namespace {

// The resolved scene's fixed layout, written directly: block mappings for the scene and each
// robot, flow mappings for their sections, strings double-quoted. (yaml-cpp's emitter wrote
// the same bytes but spent 30-45 % of a 10 000-robot run's start-up deciding, by regular
// expressions, how to quote each scalar it was told how to quote.)
class ResolvedWriter {
 public:
  std::string& text() { return text_; }

  // "  key:" at `indent` spaces, after a line break unless this opens a "- " entry; its value
  // follows after a space, a block below it on the next lines.
  void Key(int indent, const char* key) {
    if (!entry_) text_ += "\n" + std::string(static_cast<size_t>(indent), ' ');
    entry_ = false;
    text_ += key;
    text_ += ':';
    value_ = true;
  }
  // A "- " list entry at `indent`, whose first key follows on the same line.
  void Entry(int indent) {
    text_ += "\n" + std::string(static_cast<size_t>(indent), ' ') + "- ";
    entry_ = true;
    value_ = false;
  }
  void Quoted(const std::string& value) {
    Value();
    text_ += yaml::DoubleQuoted(value);
  }
  void Plain(const std::string& value) {
    Value();
    text_ += value;
  }
  void Number(double value) {
    Value();
    text_ += FormatNumber(value);
  }

  // {key: value, ...}: Open, then Field/QuotedField per key, then Close.
  void Open() {
    Value();
    text_ += '{';
    first_ = true;
  }
  void Field(const char* key, double value) {
    Separate(key);
    Number(value);
  }
  void PlainField(const char* key, const std::string& value) {
    Separate(key);
    Plain(value);
  }
  void QuotedField(const char* key, const std::string& value) {
    Separate(key);
    Quoted(value);
  }
  // key: {  (a flow mapping inside a flow mapping)
  void OpenField(const char* key) {
    Separate(key);
    Open();
  }
  void Close() {
    text_ += '}';
    first_ = false;
  }
  void List(std::initializer_list<double> values) {
    Value();
    text_ += '[';
    bool first = true;
    for (const double value : values) {
      if (!first) text_ += ", ";
      first = false;
      text_ += FormatNumber(value);
    }
    text_ += ']';
  }
  void ListField(const char* key, std::initializer_list<double> values) {
    Separate(key);
    List(values);
  }

 private:
  // The space between a block key and its value on the same line.
  void Value() {
    if (value_) text_ += ' ';
    value_ = false;
    entry_ = false;
  }
  void Separate(const char* key) {
    if (!first_) text_ += ", ";
    first_ = false;
    text_ += key;
    text_ += ": ";
  }
  std::string text_;
  bool entry_ = false;  // a "- " was just written
  bool value_ = false;  // a block key was just written
  bool first_ = true;   // no field yet in the open flow mapping
};

// time: and physics: (with each backend's own keys).
void WriteTimeAndPhysics(const Scene& scene, ResolvedWriter* out) {
  out->Key(0, "time");
  out->Open();
  out->Field("duration", scene.time.duration);
  out->Field("dt", scene.time.dt);
  out->Field("log_every", scene.time.log_every);
  out->Close();
  out->Key(0, "physics");
  out->Open();
  out->Field("rate", scene.physics.rate);
  out->Field("ground_friction", scene.physics.ground_friction);
  out->PlainField("disturbance", PhysicsDisturbanceName(scene.physics.disturbance));
  for (const BackendKeys& backend : BuiltInBackendKeys()) {
    for (const BackendKey& key : backend.keys) {
      const double value = scene.physics.param(backend.backend, key.name);
      if (key.choices.empty()) {
        out->Field(key.name.c_str(), value);
      } else {
        out->PlainField(key.name.c_str(), key.choices.at(static_cast<size_t>(value)));
      }
    }
  }
  out->Close();
}

// render: when the scene gives a camera, and world: when it has obstacles.
void WriteRenderAndWorld(const Scene& scene, ResolvedWriter* out) {
  if (scene.render_camera.given) {
    const RenderCameraConfig& camera = scene.render_camera;
    out->Key(0, "render");
    out->Open();
    out->OpenField("camera");
    out->ListField("eye", {camera.eye[0], camera.eye[1], camera.eye[2]});
    out->ListField("target", {camera.target[0], camera.target[1], camera.target[2]});
    out->Field("fov", camera.fov);
    out->Close();
    out->Close();
  }
  if (!scene.obstacles.empty()) {
    out->Key(0, "world");
    out->Key(2, "obstacles");
    for (const Obstacle& obstacle : scene.obstacles) {
      out->Entry(4);
      const bool box = obstacle.shape == Obstacle::Shape::kBox;
      out->Open();
      out->OpenField(box ? "box" : "cylinder");
      out->ListField("center", {obstacle.x, obstacle.y});
      if (box) {
        out->ListField("size", {obstacle.size_x, obstacle.size_y, obstacle.height});
        out->Field("yaw", obstacle.yaw);
      } else {
        out->Field("radius", obstacle.radius);
        out->Field("height", obstacle.height);
      }
      out->Close();
      out->Close();
    }
  }
}

// model: a file name, or the file with the URDF settings the scene gives.
void WriteModel(const RobotSpec& spec, int indent, ResolvedWriter* out) {
  out->Key(indent, "model");
  const ModelSettings& model = spec.model_settings;
  if (model.empty()) {
    out->Quoted(spec.model);
  } else {
    out->Open();
    out->QuotedField("file", spec.model);
    const auto section =
        [out](const char* name,
              std::initializer_list<std::pair<const char*, std::optional<double>>> fields) {
          bool any = false;
          for (const auto& field : fields) any = any || field.second.has_value();
          if (!any) return;
          out->OpenField(name);
          for (const auto& [key, value] : fields) {
            if (value) out->Field(key, *value);
          }
          out->Close();
        };
    section("tracker", {{"heading_gain", model.heading_gain}, {"speed_gain", model.speed_gain}});
    section("wheels", {{"friction", model.friction},
                       {"max_torque", model.max_torque},
                       {"max_speed", model.max_speed}});
    section("casters", {{"clearance", model.caster_clearance}});
    out->Close();
  }
}

// controller: the law, its keys from the catalog, then the keys every law has.
void WriteController(const RobotSpec& spec, const LawCatalog& laws, int indent,
                     ResolvedWriter* out) {
  const LawSettings& c = spec.controller;
  out->Key(indent, "controller");
  out->Open();
  out->PlainField("law", c.law);
  if (const std::shared_ptr<const LawSchema> schema = laws.Find(c.law)) {
    for (size_t i = 0; i < schema->keys.size() && i < c.params().size(); ++i) {
      const LawKey& key = schema->keys[i];
      if (key.choices.empty()) {
        out->Field(key.name.c_str(), c.params()[i]);
      } else {
        out->PlainField(key.name.c_str(), LawKeyText(key, c.params()[i]));
      }
    }
  }
  out->Field("v_min", c.v_min);
  if (std::isfinite(c.v_max)) out->Field("v_max", c.v_max);
  if (std::isfinite(c.omega_max)) out->Field("omega_max", c.omega_max);
  out->PlainField("direction", DirectionName(c.direction));
  out->Close();
}

void WriteSensingAndLink(const RobotSpec& spec, bool is_leader, int indent, ResolvedWriter* out) {
  // Written only for noisy sensors and links that are not ideal, so that scenes without any
  // stay as they were.
  const SensingParams& sensing = spec.sensing;
  if (!sensing.exact() || sensing.seed != SensingParams().seed) {
    out->Key(indent, "sensing");
    out->Open();
    out->Field("position", sensing.position);
    out->Field("heading", sensing.heading);
    out->Field("speed", sensing.speed);
    out->Field("heading_rate", sensing.heading_rate);
    out->Field("seed", sensing.seed);
    out->Close();
  }
  const LinkParams& link = spec.link;
  if (!is_leader && (!link.ideal() || link.seed != LinkParams().seed)) {
    out->Key(indent, "communication");
    out->Open();
    if (link.period > 0.0) out->Field("period", link.period);
    out->Field("delay", link.delay);
    out->Field("loss", link.loss);
    out->Field("seed", link.seed);
    out->Close();
  }
}

// One robot's keys: the leader's at `indent` 2, a follower's (a list entry) at 4.
void WriteRobot(const Scene& scene, const RobotSpec& spec, bool is_leader, ResolvedWriter* out) {
  const int indent = is_leader ? 2 : 4;
  out->Key(indent, "name");
  out->Quoted(spec.name);
  if (!is_leader) {
    out->Key(indent, "follows");
    out->Quoted(spec.follows);
    out->Key(indent, "distance");
    if (spec.distance_expression.empty()) {
      out->Number(spec.distance);
    } else {
      out->Quoted(spec.distance_expression);
    }
    out->Key(indent, "angle");
    if (spec.angle_expression.empty()) {
      out->Number(spec.angle);
    } else {
      out->Quoted(spec.angle_expression);
    }
  }
  out->Key(indent, "start");
  out->Open();
  out->Field("x", spec.start.x);
  out->Field("y", spec.start.y);
  out->Field("v", spec.start.v);
  out->Field("theta", spec.start.theta);
  out->Close();
  if (is_leader) {
    out->Key(indent, "path");
    out->Open();
    out->QuotedField("x", scene.path.x);
    out->QuotedField("y", scene.path.y);
    out->Close();
  }
  WriteModel(spec, indent, out);
  out->Key(indent, "robot");
  out->Open();
  out->Field("lambda_v", spec.lag.lambda_v);
  out->Field("lambda_theta", spec.lag.lambda_theta);
  out->Close();
  WriteController(spec, *scene.laws, indent, out);
  out->Key(indent, "disturbance");
  out->Open();
  out->QuotedField("v", spec.disturbance.v);
  out->QuotedField("theta", spec.disturbance.theta);
  out->Close();
  WriteSensingAndLink(spec, is_leader, indent, out);
}

}  // namespace

std::string ResolvedSceneYaml(const Scene& scene) {
  ResolvedWriter out;
  std::string& text = out.text();
  text.reserve(512 + 900 * scene.robots.size());
  text += "# Resolved scene: every default written out. Source: " +
          (scene.source_path.empty() ? std::string("(text)") : scene.source_path) + " (" +
          scene.source_hash + ")";
  if (!scene.overrides.empty()) {
    text += "\n# Overrides, applied in this order:";
    for (const std::string& origin : scene.overrides) text += "\n#   " + origin;
  }
  out.Key(0, "name");
  out.Quoted(scene.name);
  WriteTimeAndPhysics(scene, &out);
  WriteRenderAndWorld(scene, &out);
  out.Key(0, "leader");
  WriteRobot(scene, scene.robots.front(), true, &out);
  out.Key(0, "followers");
  for (size_t i = 1; i < scene.robots.size(); ++i) {
    out.Entry(2);
    WriteRobot(scene, scene.robots[i], false, &out);
  }
  text += "\n";
  return text;
}

}  // namespace formation
