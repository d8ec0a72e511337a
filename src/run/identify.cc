#include "run/identify.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <tuple>

#include "common/error.h"
#include "common/number_format.h"
#include "input/yaml_tree.h"
#include "model/model_cache.h"
#include "scene/scene_loader.h"

namespace formation {
namespace {

// The lags a physics robot is driven with, climbing until it stops following [1/s].
constexpr double kLadder[] = {1, 2, 3, 5, 7, 10, 15, 20, 30, 50};
// Step sizes: speed steps from rest as shares of the model's top speed, heading steps at rest.
constexpr double kSpeedShares[] = {0.1, 0.25, 0.5, 0.75, 1.0};
constexpr double kHeadingSteps[] = {0.1, 0.25, 0.5, 1.0, 2.0};  // [rad]
constexpr double kSaturatingShare = 1.5;  // of the top speed, to find the speed it reaches
constexpr double kSpinStep = 3.0;         // [rad] at rest, to find the yaw rate in place
constexpr double kRateWindow = 0.01;      // [s] over which the yaw rate is measured

std::string N(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g", value);
  return text;
}

// The robot under test at the origin at rest and one parked far away (a scene needs a
// follower), both on `model`, with lags (lambda_v, lambda_theta).
Scene OneRobot(const std::string& model, const ModelSettings& settings,
               const std::vector<std::string>& model_path, double dt, const PhysicsConfig& physics,
               double lambda_v, double lambda_theta) {
  Scene scene = ParseScene("name: identify\ntime: {duration: 1000, dt: " + FormatNumber(dt) +
                               ", log_every: " + FormatNumber(dt) + "}\nmodel: " + yaml::DoubleQuoted(model) +
                               "\nleader: {name: robot, start: {x: 0, y: 0, v: 0, theta: 0}, "
                               "path: {x: \"t\", y: \"0\"}}\nfollowers:\n  - {name: parked, "
                               "distance: 1, angle: 0, start: {x: -50, y: 50}}\n",
                           "identify.yaml");
  scene.physics = physics;
  scene.model_path = model_path;
  for (RobotSpec& robot : scene.robots) {
    robot.lag = {lambda_v, lambda_theta};
    robot.model_settings = settings;
  }
  return scene;
}

// The body's departure from y(t) = size (1 − e^(−λt)), RMS as a share of the step, over the
// lag's settling: five time constants 5/λ (all of the response when it is shorter), so that the
// share does not shrink with a longer response.
double Departure(const StepResponse& response, double lambda) {
  const double window = 5.0 / lambda;
  double sum = 0.0;
  size_t count = 0;
  for (size_t k = 0; k < response.t.size() && (count == 0 || response.t[k] <= window); ++k) {
    const double model = response.size * (1.0 - std::exp(-lambda * response.t[k]));
    sum += (response.body[k] - model) * (response.body[k] - model);
    ++count;
  }
  return std::sqrt(sum / static_cast<double>(std::max<size_t>(1, count))) / std::abs(response.size);
}

// The λ of least squared departure over the whole response.
double FitError(const StepResponse& response, double lambda) {
  double sum = 0.0;
  for (size_t k = 0; k < response.t.size(); ++k) {
    const double model = response.size * (1.0 - std::exp(-lambda * response.t[k]));
    sum += (response.body[k] - model) * (response.body[k] - model);
  }
  return sum;
}

// The lags FitLag searches: log10 of the slowest and fastest [1/s].
constexpr double kSlowestFitLog = -2.0, kFastestFitLog = 3.5;

// The λ of least squared departure: a logarithmic scan, then golden sections around the best.
double FitLag(const StepResponse& response) {
  double best = 1.0, best_departure = 1e300;
  for (double log_lambda = kSlowestFitLog; log_lambda <= kFastestFitLog; log_lambda += 0.05) {
    const double departure = FitError(response, std::pow(10.0, log_lambda));
    if (departure < best_departure) best_departure = departure, best = log_lambda;
  }
  double low = best - 0.05, high = best + 0.05;
  const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int i = 0; i < 60; ++i) {
    const double a = high - golden * (high - low), b = low + golden * (high - low);
    if (FitError(response, std::pow(10.0, a)) < FitError(response, std::pow(10.0, b))) {
      high = b;
    } else {
      low = a;
    }
  }
  return std::pow(10.0, 0.5 * (low + high));
}

class Identifier {
 public:
  Identifier(const IdentifyRequest& request, const Backend& backend)
      : request_(request), backend_(backend) {}

  // Holds a speed (or heading) command of `size` from rest for `seconds`.
  StepResponse Respond(bool heading, double size, double lambda, double seconds) const {
    const Scene scene =
        OneRobot(request_.model, request_.model_settings, request_.model_path, request_.dt,
                 request_.physics, heading ? 10.0 : lambda, heading ? lambda : 10.0);
    BuiltPlant built = backend_.build(scene);
    Plant& plant = *built.plant;
    Commands commands;
    commands.Resize(2);
    (heading ? commands.theta_cmd : commands.v_cmd)[0] = size;
    StepResponse response;
    response.heading = heading;
    response.size = size;
    response.lambda_request = lambda;
    const long steps = std::lround(seconds / request_.dt);
    for (long k = 0; k < steps; ++k) {
      plant.Advance(commands, static_cast<double>(k) * request_.dt, request_.dt);
      if (!plant.fault().empty()) {
        throw InputError(request_.model + ": under " + backend_.name + " the robot failed in a " +
                         (heading ? "heading" : "speed") + " step of " + N(size) + ": " +
                         plant.fault());
      }
      response.t.push_back(static_cast<double>(k + 1) * request_.dt);
      response.body.push_back(heading ? plant.states().theta[0] : plant.states().v[0]);
      if (!std::isfinite(response.body.back())) {
        throw InputError(request_.model + ": under " + backend_.name + " the robot's " +
                         (heading ? "heading" : "speed") +
                         " went non-finite at t = " + N(response.t.back()) + " s in a step of " +
                         N(size) + " at lag " + N(lambda) + "/s; nothing was fitted");
      }
    }
    response.lambda_fit = FitLag(response);
    response.rms_fit = Departure(response, response.lambda_fit);
    response.rms_request = Departure(response, lambda);
    return response;
  }

  const IdentifyRequest& request() const { return request_; }

 private:
  const IdentifyRequest& request_;
  const Backend& backend_;
};

// The speed reached under a command beyond the top speed, and the yaw rate turning in place,
// each response `seconds` long.
void MeasureLimits(const Identifier& identifier, double top_speed, double request_v,
                   double request_theta, double speed_seconds, double spin_seconds,
                   Identification* out) {
  const StepResponse run =
      identifier.Respond(false, kSaturatingShare * top_speed, request_v, speed_seconds);
  const size_t from = run.body.size() * 3 / 4;
  double sum = 0.0;
  for (size_t k = from; k < run.body.size(); ++k) sum += run.body[k];
  out->v_max = sum / static_cast<double>(run.body.size() - from);
  const StepResponse spin = identifier.Respond(true, kSpinStep, request_theta, spin_seconds);
  const auto window =
      static_cast<size_t>(std::max(1L, std::lround(kRateWindow / identifier.request().dt)));
  out->omega_max = 0.0;
  for (size_t k = 0; k + window < spin.body.size(); ++k) {
    out->omega_max = std::max(out->omega_max, std::abs(spin.body[k + window] - spin.body[k]) /
                                                  (spin.t[k + window] - spin.t[k]));
  }
}

// Long enough for a lag of `lambda` to settle (five time constants), within [low, high] [s].
double Settling(double lambda, double low, double high) {
  return std::clamp(5.0 / lambda, low, high);
}

}  // namespace

std::vector<std::pair<std::string, std::string>> ModelRefusals(
    const std::string& model, const ModelSettings& settings,
    const std::vector<std::string>& model_path) {
  const Scene scene = OneRobot(model, settings, model_path, 0.001, PhysicsConfig{}, 10.0, 10.0);
  std::vector<std::pair<std::string, std::string>> refusals;
  for (const Backend& backend : Backends()) {
    if (!backend.physics_engine) continue;
    std::string why;
    try {
      backend.check(scene);
      RealisedLagWarnings(scene, backend);
    } catch (const InputError& error) {
      why = error.what();
    }
    refusals.emplace_back(backend.name, why);
  }
  return refusals;
}

void CheckIdentifyLag(const std::string& what, double lambda, double dt) {
  if (!(lambda > 0.0 && lambda <= 1e6)) {
    throw InputError(what + " = " + N(lambda) +
                     ": a lag is a number in (0, 1e6] 1/s, as robot.lambda_v and "
                     "robot.lambda_theta are in a scene");
  }
  const double fastest =
      std::min(1.0 / (kSamplesPerTimeConstant * dt), std::pow(10.0, kFastestFitLog));
  if (lambda > fastest) {
    throw InputError(what + " = " + N(lambda) + "/s: faster than identify resolves at its " +
                     "control period of " + N(dt * 1000) + " ms (a time constant of at least " +
                     N(kSamplesPerTimeConstant) + " steps): at most " + N(fastest) + "/s");
  }
}

namespace {

// Refuses to fit a response the body did not show: a step it did not move in, or one whose
// closest first-order lag is at an end of the lags searched.
void CheckFittable(const std::string& model, const std::string& backend,
                   const StepResponse& response) {
  double reached = 0.0;
  for (const double value : response.body) reached = std::max(reached, std::abs(value));
  const char* kind = response.heading ? "heading" : "speed";
  const char* unit = response.heading ? " rad" : " m/s";
  if (reached < 0.05 * std::abs(response.size)) {
    throw InputError(model + ": under " + backend + " the robot did not move: a " + kind +
                     " step of " + N(response.size) + unit + " reached at most " + N(reached) +
                     unit + " in " + N(response.t.empty() ? 0.0 : response.t.back()) +
                     " s (are its wheels' torque and speed limits, and its mass, what you "
                     "meant?); nothing was fitted");
  }
  const double log_fit = std::log10(response.lambda_fit);
  if (log_fit < kSlowestFitLog + 0.01 || log_fit > kFastestFitLog - 0.01) {
    throw InputError(model + ": under " + backend + " the " + kind + " step of " +
                     N(response.size) + unit + " is no first-order lag between " +
                     N(std::pow(10.0, kSlowestFitLog)) + " and " +
                     N(std::pow(10.0, kFastestFitLog)) +
                     "/s (the closest is at the end of "
                     "that range); nothing was fitted");
  }
}

// The reference steps' responses by (heading, lag), each run once: the ladder's are kept for
// the step set.
class ReferenceSteps {
 public:
  ReferenceSteps(const Identifier& identifier, const IdentifyRequest& request,
                 const std::string& backend, const Identification& out)
      : identifier_(identifier), request_(request), backend_(backend), out_(out) {}

  const StepResponse& At(bool heading, double lambda) {
    auto it = responses_.find({heading, lambda});
    if (it == responses_.end()) {
      const double size = heading ? out_.reference_heading : out_.reference_speed;
      it = responses_
               .emplace(std::pair{heading, lambda},
                        identifier_.Respond(heading, size, lambda, request_.step_seconds))
               .first;
      CheckFittable(request_.model, backend_, it->second);
    }
    return it->second;
  }

 private:
  const Identifier& identifier_;
  const IdentifyRequest& request_;
  const std::string backend_;
  const Identification& out_;
  std::map<std::pair<bool, double>, StepResponse> responses_;
};

// The lags to judge the robot at: given, or the fastest rung of the ladder it follows.
void ClimbLadder(const IdentifyRequest& request, ReferenceSteps* reference,
                 const std::function<void(const std::string&)>& say, Identification* out) {
  out->request_v = request.lambda_v;
  out->request_theta = request.lambda_theta;
  bool speed_climbing = request.lambda_v <= 0.0, heading_climbing = request.lambda_theta <= 0.0;
  for (const double lambda : kLadder) {
    if (!speed_climbing && !heading_climbing) break;
    say("lags " + N(lambda) + "/s");
    LadderRung rung;
    rung.lambda_request = lambda;
    if (speed_climbing) {
      rung.speed_share = reference->At(false, lambda).rms_request;
      if (rung.speed_share <= kFollowedShare || out->request_v <= 0.0) out->request_v = lambda;
      speed_climbing = rung.speed_share <= kFollowedShare;
    }
    if (heading_climbing) {
      rung.heading_share = reference->At(true, lambda).rms_request;
      if (rung.heading_share <= kFollowedShare || out->request_theta <= 0.0) {
        out->request_theta = lambda;
      }
      heading_climbing = rung.heading_share <= kFollowedShare;
    }
    out->ladder.push_back(rung);
  }
}

// Every step size at those lags; the reference steps' fits are the lags identified (the
// closest first-order lag, followed within 5 % or not).
void RespondToEveryStep(const Identifier& identifier, const IdentifyRequest& request,
                        ReferenceSteps* reference,
                        const std::function<void(const std::string&)>& say, Identification* out) {
  for (const double share : kSpeedShares) {
    say("speed step " + N(share * out->top_speed) + " m/s");
    out->steps.push_back(share * out->top_speed == out->reference_speed
                             ? reference->At(false, out->request_v)
                             : identifier.Respond(false, share * out->top_speed, out->request_v,
                                                  request.step_seconds));
  }
  for (const double size : kHeadingSteps) {
    say("heading step " + N(size) + " rad");
    out->steps.push_back(
        size == out->reference_heading
            ? reference->At(true, out->request_theta)
            : identifier.Respond(true, size, out->request_theta, request.step_seconds));
  }
  out->lambda_v = reference->At(false, out->request_v).lambda_fit;
  out->lambda_theta = reference->At(true, out->request_theta).lambda_fit;
  for (const StepResponse& step : out->steps) {
    if (step.rms_request > kFollowedShare) continue;
    double& largest = step.heading ? out->largest_heading_step : out->largest_speed_step;
    largest = std::max(largest, step.size);
  }
}

}  // namespace

Identification IdentifyRobot(const IdentifyRequest& request,
                             const std::function<void(const std::string&)>& progress) {
  if (request.lambda_v != 0.0) CheckIdentifyLag("lambda_v", request.lambda_v, request.dt);
  if (request.lambda_theta != 0.0) {
    CheckIdentifyLag("lambda_theta", request.lambda_theta, request.dt);
  }
  const Backend& backend = FindBackend(request.backend, "--backend");
  const SharedRobotModel model =
      CachedRobotModel(request.model, request.model_settings, request.model_path);
  Identification out;
  out.model = request.model;
  out.model_name = model->name;
  out.backend = backend.name;
  out.top_speed = model->top_speed();
  out.top_yaw_rate = model->top_yaw_rate();
  out.reference_speed = 0.5 * out.top_speed;
  const Identifier identifier(request, backend);
  const auto say = [&progress](const std::string& what) {
    if (progress) progress(what);
  };
  ReferenceSteps reference(identifier, request, backend.name, out);
  ClimbLadder(request, &reference, say, &out);
  RespondToEveryStep(identifier, request, &reference, say, &out);
  if (backend.physics_engine) {
    say("limits");
    MeasureLimits(identifier, out.top_speed, out.request_v, out.request_theta, request.step_seconds,
                  request.step_seconds, &out);
  } else {  // the paper's model follows any command
    out.v_max = out.omega_max = std::numeric_limits<double>::infinity();
  }
  return out;
}

std::string IdentifiedSceneBlock(const Identification& id) {
  std::string block = "# " + id.model_name + " under " + id.backend +
                      " (formation identify): follows the lag model within 5 % on speed steps "
                      "up to " +
                      N(id.largest_speed_step) + " m/s and heading steps up to " +
                      N(id.largest_heading_step) + " rad\n" +
                      "robot: {lambda_v: " + N(id.lambda_v) +
                      ", lambda_theta: " + N(id.lambda_theta) + "}\n";
  if (std::isfinite(id.v_max)) {
    block += "controller: {v_max: " + N(id.v_max) + ", omega_max: " + N(id.omega_max) +
             "}   # the top speed and yaw rate in place it reached\n";
  }
  return block;
}

RealisedLagCheck CheckRealisedLags(const RobotSpec& robot, const RobotModel& model,
                                   const Scene& scene, const Backend& backend) {
  IdentifyRequest request;
  request.model = robot.model;
  request.model_settings = robot.model_settings;
  request.model_path = scene.model_path;
  request.backend = backend.name;
  request.dt = scene.time.dt;
  request.physics = scene.physics;
  const Identifier identifier(request, backend);
  RealisedLagCheck check;
  check.speed_step = 0.5 * std::min(model.top_speed(), robot.controller.v_max);
  const double v_seconds = Settling(robot.lag.lambda_v, 0.5, 2.0);
  check.speed_share =
      identifier.Respond(false, check.speed_step, robot.lag.lambda_v, v_seconds).rms_request;
  check.heading_share =
      identifier
          .Respond(true, 1.0, robot.lag.lambda_theta, Settling(robot.lag.lambda_theta, 0.5, 2.0))
          .rms_request;
  // The top speed needs the body to get there; the spin's top rate comes early.
  Identification limits;
  MeasureLimits(identifier, model.top_speed(), robot.lag.lambda_v, robot.lag.lambda_theta,
                std::max(1.0, v_seconds), 1.0, &limits);
  check.v_max = limits.v_max;
  check.omega_max = limits.omega_max;
  return check;
}

std::vector<std::string> RealisedLagWarnings(const Scene& scene, const Backend& backend) {
  if (!backend.physics_engine) return {};
  // The model (file and settings: one shared object), backend, lags, speed limit, physics.
  using Key = std::tuple<const RobotModel*, std::string, double, double, double, double, double,
                         double, std::vector<double>>;
  static std::mutex mutex;
  static std::map<Key, RealisedLagCheck> checked;
  std::map<std::string, std::vector<std::string>> robots_of;  // warning -> robots
  std::vector<std::string> order;
  const std::vector<SharedRobotModel> models = SceneRobotModels(scene);
  for (size_t i = 0; i < scene.robots.size(); ++i) {
    const RobotSpec& robot = scene.robots[i];
    const RobotModel& model = *models[i];
    const PhysicsConfig& physics = scene.physics;
    std::vector<double> own;  // the backend's own keys (backends/)
    for (const BackendKey& each : backend.keys)
      own.push_back(physics.param(backend.name, each.name));
    const Key key{&model,
                  backend.name,
                  robot.lag.lambda_v,
                  robot.lag.lambda_theta,
                  robot.controller.v_max,
                  scene.time.dt,
                  physics.rate,
                  physics.ground_friction,
                  own};
    RealisedLagCheck check;
    {
      const std::lock_guard<std::mutex> lock(mutex);
      auto it = checked.find(key);
      if (it == checked.end()) {
        it = checked.emplace(key, CheckRealisedLags(robot, model, scene, backend)).first;
      }
      check = it->second;
    }
    const std::string identify = "`formation identify " + robot.model + " --backend " +
                                 backend.name + "` finds what it follows";
    std::vector<std::string> warnings;
    if (check.speed_share > kFollowedShare) {
      warnings.push_back("robot.lambda_v = " + N(robot.lag.lambda_v) + "/s is more than model " +
                         model.name + " realises under " + backend.name + ": its speed step 0 -> " +
                         N(check.speed_step) + " m/s departs " + N(100 * check.speed_share) +
                         " % RMS from the lag (5 % allowed); " + identify);
    }
    if (check.heading_share > kFollowedShare) {
      warnings.push_back("robot.lambda_theta = " + N(robot.lag.lambda_theta) +
                         "/s is more than model " + model.name + " realises under " + backend.name +
                         ": its heading step of 1 rad departs " + N(100 * check.heading_share) +
                         " % RMS from the lag (5 % allowed); " + identify);
    }
    if (robot.controller.v_max > 1.001 * check.v_max) {
      warnings.push_back("controller.v_max = " + N(robot.controller.v_max) +
                         " m/s is above the top speed identified for model " + model.name +
                         " under " + backend.name + ", " + N(check.v_max) + " m/s");
    }
    if (robot.controller.omega_max > 1.001 * check.omega_max) {
      warnings.push_back("controller.omega_max = " + N(robot.controller.omega_max) +
                         " rad/s is above the yaw rate in place identified for model " +
                         model.name + " under " + backend.name + ", " + N(check.omega_max) +
                         " rad/s");
    }
    for (const std::string& warning : warnings) {
      if (robots_of[warning].empty()) order.push_back(warning);
      robots_of[warning].push_back(robot.name);
    }
  }
  std::vector<std::string> out;
  for (const std::string& warning : order) {
    const std::vector<std::string>& robots = robots_of[warning];
    std::string names;
    for (size_t k = 0; k < robots.size() && k < 6; ++k) names += (k ? ", " : "") + robots[k];
    if (robots.size() > 6) names += " and " + std::to_string(robots.size() - 6) + " more";
    out.push_back((robots.size() == 1 ? "robot " : "robots ") + names + ": " + warning);
  }
  return out;
}

}  // namespace formation
