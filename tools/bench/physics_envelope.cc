// How closely a physics robot follows the paper's lag model, and what it costs: the tables of
// the physics notes (README "What the physics shows", tools/BENCHMARKS.md), measured.
//
//   physics_envelope [--engine bullet|ode|mujoco] [--ode-solver step|quick]
//                    [--mujoco-cone pyramidal|elliptic] ...   (default bullet)
//   physics_envelope [--model FILE] [--iterations N]   step responses of one robot
//   physics_envelope --solver-table [--model FILE]     solver iterations -> wheel error, cost
//   physics_envelope --rate-table [--model FILE]       physics rate x iterations -> accuracy,
//                                                      wheel-target replay, cost
//
// Each step response holds one command from a steady start for 2 s and compares the body with
// the unclamped lag model of eq. (1) driven by the same command (tracker.csv's v_lag,
// theta_lag): the RMS departure as a share of the step, the largest tilt, and the share of
// physics steps at which the tracker's own model had to be held to the body (anti-windup).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "common/number_format.h"
#include "formation/formation_controller.h"
#include "lattice_scene.h"
#include "model/robot_model.h"
#include "physics/bullet_plant.h"
#include "physics/mujoco_plant.h"
#include "physics/ode_plant.h"
#include "physics/wheel_replay.h"
#include "scene/scene_loader.h"
#include "sim/simulator.h"

namespace formation {
namespace {

constexpr double kDt = 0.001;  // [s]

// The engine under test (--engine, --ode-solver); --iterations sets its solver's iterations.
std::string g_engine = "bullet";
std::string g_ode_solver = "step";
std::string g_mujoco_cone = "pyramidal";

// "bullet, 10 solver iterations", "ode, dWorldStep", "mujoco, Newton 10 iterations".
std::string EngineName(int iterations) {
  if (g_engine == "mujoco") {
    return "mujoco, Newton " + std::to_string(iterations) + " iterations, " + g_mujoco_cone +
           " cone";
  }
  if (g_engine != "ode") return "bullet, " + std::to_string(iterations) + " solver iterations";
  return g_ode_solver == "quick"
             ? "ode, dWorldQuickStep " + std::to_string(iterations) + " iterations"
             : std::string("ode, dWorldStep");
}

std::unique_ptr<RigidBodyPlant> MakePlant(const Scene& scene, int worlds = 0) {
  if (g_engine == "ode") return std::make_unique<OdePlant>(scene, worlds);
  if (g_engine == "mujoco") return std::make_unique<MujocoPlant>(scene, worlds);
  return std::make_unique<BulletPlant>(scene, worlds);
}

// The engine's solver iterations in `scene` (dWorldStep has none).
void SetIterations(int iterations, Scene* scene) {
  scene->physics.set_param("bullet", "solver_iterations", iterations);
  scene->physics.set_param("ode", "ode_iterations", iterations);
  scene->physics.set_param("mujoco", "mujoco_iterations", iterations);
}

// One robot under test at the origin (the leader) and one parked far away (a scene needs a
// follower); both on `model`.
Scene OneRobot(const std::string& model, int iterations, double v0, double duration = 5.0,
               double dt = kDt) {
  const std::string yaml = "name: envelope\ntime: {duration: " + FormatNumber(duration) +
                           ", dt: " + FormatNumber(dt) + ", log_every: " + FormatNumber(dt) +
                           "}\nphysics: {solver_iterations: " + std::to_string(iterations) +
                           ", ode_iterations: " + std::to_string(iterations) +
                           ", mujoco_iterations: " + std::to_string(iterations) +
                           ", mujoco_cone: " + g_mujoco_cone +
                           ", ode_solver: " + g_ode_solver + ", rate: " + FormatNumber(1.0 / dt) +
                           "}\nmodel: \"" + model +
                           "\"\nleader: {name: a, start: {x: 0, y: 0, v: " + std::to_string(v0) +
                           ", theta: 0}, path: {x: \"t\", y: \"0\"}}\n"
                           "followers:\n  - {name: b, distance: 1, angle: 0, start: {x: -50, y: "
                           "50}}\n";
  return ParseScene(yaml, "envelope.yaml");
}

struct StepResult {
  double rms_share = 0.0;      // RMS departure from the lag model / step size
  double max_tilt = 0.0;       // [deg]
  double clamped_share = 0.0;  // of the physics steps
  double speed_extreme = 0.0;  // most negative V seen (speed drift of heading steps) [m/s]
  std::string fault;
};

// Holds (v_cmd, θc) on robot a starting at speed v0 for `duration`; compares V (or θ) with the
// unclamped lag model.
StepResult Step(const std::string& model, int iterations, double v0, double v_cmd, double theta_cmd,
                bool heading, double duration = 2.0, double dt = kDt) {
  const std::unique_ptr<RigidBodyPlant> plant_owned =
      MakePlant(OneRobot(model, iterations, v0, 5.0, dt));
  RigidBodyPlant& plant = *plant_owned;
  Commands commands;
  commands.Resize(2);
  commands.v_cmd[0] = v_cmd;
  commands.theta_cmd[0] = theta_cmd;
  StepResult result;
  result.speed_extreme = v0;
  const long steps = std::lround(duration / dt);
  double sum = 0.0;
  long clamped = 0;
  for (long k = 0; k < steps && plant.fault().empty(); ++k) {
    plant.Advance(commands, static_cast<double>(k) * dt, dt);
    const TrackerSample& sample = plant.tracker()[0];
    const double error =
        heading ? plant.states().theta[0] - sample.theta_lag : plant.states().v[0] - sample.v_lag;
    sum += error * error;
    clamped += sample.clamped;
    result.speed_extreme = std::min(result.speed_extreme, plant.states().v[0]);
  }
  const double size = heading ? std::abs(theta_cmd) : std::abs(v_cmd - v0);
  result.rms_share = std::sqrt(sum / static_cast<double>(steps)) / size;
  result.clamped_share = static_cast<double>(clamped) / static_cast<double>(steps);
  result.fault = plant.fault();
  result.max_tilt = plant.RobotFacts()[0].max_tilt_deg;
  return result;
}

void StepTable(const std::string& model, int iterations) {
  std::printf("Model %s, %s, 1000 Hz physics, lag rates 10/s\n\n", model.c_str(),
              EngineName(iterations).c_str());
  std::printf(
      "| step | RMS departure from the lag model (share of the step) | tracker model held to "
      "the body | most negative V | max tilt | fault |\n|---|---:|---:|---:|---:|---|\n");
  struct Case {
    const char* name;
    double v0, v_cmd, theta_cmd;
    bool heading;
  };
  const Case cases[] = {
      {"speed 0 -> 0.5 m/s", 0.0, 0.5, 0.0, false},
      {"speed 0 -> 1 m/s", 0.0, 1.0, 0.0, false},
      {"speed 0 -> 3 m/s", 0.0, 3.0, 0.0, false},
      {"speed 1 -> -1 m/s", 1.0, -1.0, 0.0, false},
      {"heading 0.5 rad at rest", 0.0, 0.0, 0.5, true},
      {"heading 1 rad at rest", 0.0, 0.0, 1.0, true},
      {"heading 2 rad at rest", 0.0, 0.0, 2.0, true},
      {"heading 0.5 rad at 1 m/s", 1.0, 1.0, 0.5, true},
      {"heading 1 rad at 1 m/s", 1.0, 1.0, 1.0, true},
      {"heading 2 rad at 1 m/s", 1.0, 1.0, 2.0, true},
      {"heading -2 rad at 3 m/s", 3.0, 3.0, -2.0, true},
  };
  for (const Case& c : cases) {
    const StepResult r = Step(model, iterations, c.v0, c.v_cmd, c.theta_cmd, c.heading);
    std::printf("| %s | %.1f %% | %.1f %% | %.3f m/s | %.1f° | %s |\n", c.name, 100 * r.rms_share,
                100 * r.clamped_share, r.speed_extreme, r.max_tilt,
                r.fault.empty() ? "none" : r.fault.c_str());
  }
  // Creep: held at Vc = 0, θc = 0 for 5 s from rest.
  const std::unique_ptr<RigidBodyPlant> plant_owned = MakePlant(OneRobot(model, iterations, 0.0));
  RigidBodyPlant& plant = *plant_owned;
  Commands hold;
  hold.Resize(2);
  for (long k = 0; k < 5000; ++k) plant.Advance(hold, static_cast<double>(k) * kDt, kDt);
  std::printf("\nHeld at Vc = 0, θc = 0 from rest for 5 s: V = %.2g m/s, drifted %.2g m.\n",
              plant.states().v[0], std::hypot(plant.states().x[0], plant.states().y[0]));
}

// Wheel speed error against the logged targets in a steady turning drive (1 m/s, 0.5 rad/s,
// the last second of 3 s), and the real-time factor of paper_square_limited's first 10 s.
void SolverTable(const std::string& model) {
  std::printf("Model %s, %s, 1000 Hz physics\n\n", model.c_str(), g_engine.c_str());
  std::printf(
      "| solver iterations | wheel off its target, straight 1 m/s [rad/s] | turning 0.5 rad/s "
      "[rad/s] | paper_square_limited 10 s, real-time factor |\n|---:|---:|---:|---:|\n");
  for (const int iterations : {5, 10, 20, 30, 50, 100, 200}) {
    // Mean |wheel − target| [rad/s] over the last second of 3 s, driving straight at 1 m/s
    // (turn_rate 0) and turning at 0.5 rad/s.
    double errors[2] = {0.0, 0.0};
    for (const int turning : {0, 1}) {
      const std::unique_ptr<RigidBodyPlant> plant_owned =
          MakePlant(OneRobot(model, iterations, 1.0));
      RigidBodyPlant& plant = *plant_owned;
      Commands commands;
      commands.Resize(2);
      commands.v_cmd[0] = 1.0;
      long samples = 0;
      for (long k = 0; k < 3000; ++k) {
        const double t = static_cast<double>(k) * kDt;
        if (turning) commands.theta_cmd[0] = 0.5 * t + 0.05;  // the lag model turns at 0.5 rad/s
        plant.Advance(commands, t, kDt);
        if (k < 2000) continue;
        const TrackerSample& s = plant.tracker()[0];
        errors[turning] += std::abs(s.wheel_left - s.wheel_left_target) +
                           std::abs(s.wheel_right - s.wheel_right_target);
        samples += 2;
      }
      errors[turning] /= static_cast<double>(samples);
    }
    Scene scene =
        LoadSceneFile(std::string(FORMATION_SOURCE_DIR) + "/scenes/paper_square_limited.yaml");
    for (RobotSpec& robot : scene.robots) robot.model = model;
    SetIterations(iterations, &scene);
    TimeConfig time = scene.time;
    time.duration = 10.0;
    OverrideTime(time, "physics_envelope", &scene);
    const FormationController controller(scene);
    const std::unique_ptr<RigidBodyPlant> paper_owned = MakePlant(scene);
    RigidBodyPlant& paper = *paper_owned;
    const RunSummary summary = Simulate(scene, controller, paper, RunOptions{});
    std::printf("| %d | %.2g | %.2g | %.1fx%s |\n", iterations, errors[0], errors[1],
                summary.real_time_factor,
                summary.status == RunStatus::kOk ? "" : (" (" + summary.message + ")").c_str());
  }
}

// One robot driven at 1 m/s for 12 s on `drive`, one physics step per control step of dt,
// against the replays of its wheel targets on exact kinematics (physics/wheel_replay.h) and in
// ODE (RigidBodyPlant::ReplayWheelTargets on the same robot in ODE).
struct Replays {
  ReplayGap kinematic, ode;
};
Replays Replay(const std::string& model_file, int iterations, double dt, const ReplayDrive& drive) {
  constexpr double kDuration = 12.0;  // [s]
  const Scene scene = OneRobot(model_file, iterations, 1.0, kDuration, dt);
  const std::unique_ptr<RigidBodyPlant> plant_owned = MakePlant(scene);
  RigidBodyPlant& plant = *plant_owned;
  const RobotModel model = LoadRobotModel(model_file);
  std::string fault;
  const RecordedDrive record =
      DriveAndRecord(plant, 1.0, drive.heading, dt, std::lround(kDuration / dt), &fault);
  Replays replays;
  replays.kinematic = GapTo(ReplayOnKinematics(record, model), record.x, record.y, record.theta);
  replays.kinematic.fault = fault;
  OdePlant replayer(scene);
  replays.ode = BodyAgainstReplay(replayer, record, model);
  if (!fault.empty()) replays.ode.fault = fault;
  return replays;
}

// Real-time factor of bullet_bench's 100-robot lattice (tools/bench/lattice_scene.h) for 2 s,
// one physics step per control step of dt, all robots on `model`.
double LatticeRealTimeFactor(const std::string& model, int iterations, double dt) {
  Scene scene = ParseScene(LatticeYaml(99, 2.0, dt), "lattice.yaml");
  for (RobotSpec& robot : scene.robots) robot.model = model;
  scene.physics.rate = 1.0 / dt;
  SetIterations(iterations, &scene);
  const FormationController controller(scene);
  const std::unique_ptr<RigidBodyPlant> plant_owned = MakePlant(scene, 1);
  RigidBodyPlant& plant = *plant_owned;
  const RunSummary summary = Simulate(scene, controller, plant, RunOptions{});
  return summary.status == RunStatus::kOk ? summary.real_time_factor : std::nan("");
}

std::string Percent(double share) {
  if (std::isnan(share)) return "–";
  char text[32];
  std::snprintf(text, sizeof text, "%.2f %%", 100 * share);
  return text;
}

// Physics rate × solver iterations -> the accuracy the tests hold (step responses against the
// lag model) and the wheel-target replay's drift and turn error, against the cost.
void RateTable(const std::string& model) {
  std::printf("Model %s, %s; control step = one physics step; one world, one thread\n\n",
              model.c_str(), g_engine.c_str());
  std::printf(
      "| physics Hz | solver iterations | speed 0 -> 1 m/s | heading 0.5 rad at rest | heading "
      "0.5 rad at 1 m/s | hard turn 3 m/s, -2 rad: max tilt | replay drift straight / circle / "
      "S-curve [per m] | replay turn error circle / S-curve | against an ODE replay: drift "
      "straight / circle / S-curve [per m] | against ODE: turn error circle / S-curve | 100-robot "
      "lattice, real-time factor |\n|---:|---:|---:|---:|---:|---:|---|---|---|---|---:|\n");
  for (const double rate : {1000.0, 500.0, 250.0, 200.0, 125.0, 100.0, 50.0}) {
    for (const int iterations : {5, 10, 20, 100}) {
      // dWorldStep has no iterations: one row per rate. MuJoCo's Newton converges in a few:
      // one row per rate, at its default 100.
      if (g_engine == "ode" && g_ode_solver == "step" && iterations != 10) continue;
      if ((g_engine == "mujoco") != (iterations == 100)) continue;
      const double dt = 1.0 / rate;
      const StepResult speed = Step(model, iterations, 0.0, 1.0, 0.0, false, 2.0, dt);
      const StepResult at_rest = Step(model, iterations, 0.0, 0.0, 0.5, true, 2.0, dt);
      const StepResult driving = Step(model, iterations, 1.0, 1.0, 0.5, true, 2.0, dt);
      const StepResult hard = Step(model, iterations, 3.0, 3.0, -2.0, true, 2.0, dt);
      const Replays straight = Replay(model, iterations, dt, ReplayDrives()[0]);
      const Replays circle = Replay(model, iterations, dt, ReplayDrives()[1]);
      const Replays s_curve = Replay(model, iterations, dt, ReplayDrives()[2]);
      std::string faults;
      for (const std::string* fault :
           {&speed.fault, &at_rest.fault, &driving.fault, &hard.fault, &straight.kinematic.fault,
            &circle.kinematic.fault, &s_curve.kinematic.fault, &straight.ode.fault,
            &circle.ode.fault, &s_curve.ode.fault}) {
        if (!fault->empty()) faults += " (" + *fault + ")";
      }
      const auto drifts = [](const Replays& a, const Replays& b, const Replays& c, bool ode) {
        const auto of = [ode](const Replays& r) { return ode ? r.ode : r.kinematic; };
        return Percent(of(a).drift_per_metre) + " / " + Percent(of(b).drift_per_metre) + " / " +
               Percent(of(c).drift_per_metre);
      };
      std::printf("| %.0f | %d | %s | %s | %s | %.1f° | %s | %s / %s | %s | %s / %s | %.2fx |%s\n",
                  rate, iterations, Percent(speed.rms_share).c_str(),
                  Percent(at_rest.rms_share).c_str(), Percent(driving.rms_share).c_str(),
                  hard.max_tilt, drifts(straight, circle, s_curve, false).c_str(),
                  Percent(circle.kinematic.turn_error).c_str(),
                  Percent(s_curve.kinematic.turn_error).c_str(),
                  drifts(straight, circle, s_curve, true).c_str(),
                  Percent(circle.ode.turn_error).c_str(), Percent(s_curve.ode.turn_error).c_str(),
                  LatticeRealTimeFactor(model, iterations, dt), faults.c_str());
      std::fflush(stdout);
    }
  }
}

}  // namespace
}  // namespace formation

int main(int argc, char** argv) {
  std::string model = std::string(FORMATION_SOURCE_DIR) + "/models/diffbot.yaml";
  int iterations = -1;  // the engine's default
  bool solver_table = false, rate_table = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--model" && i + 1 < argc) {
      model = argv[++i];
    } else if (arg == "--iterations" && i + 1 < argc) {
      iterations = std::atoi(argv[++i]);
    } else if (arg == "--engine" && i + 1 < argc) {
      formation::g_engine = argv[++i];
    } else if (arg == "--ode-solver" && i + 1 < argc) {
      formation::g_ode_solver = argv[++i];
    } else if (arg == "--mujoco-cone" && i + 1 < argc) {
      formation::g_mujoco_cone = argv[++i];
    } else if (arg == "--solver-table") {
      solver_table = true;
    } else if (arg == "--rate-table") {
      rate_table = true;
    } else {
      std::fprintf(stderr,
                   "usage: physics_envelope [--engine bullet|ode|mujoco] [--ode-solver step|quick] "
                   "[--mujoco-cone pyramidal|elliptic] "
                   "[--model FILE] [--iterations N] [--solver-table | --rate-table]\n");
      return arg == "--help" || arg == "-h" ? 0 : 1;
    }
  }
  const std::string& engine = formation::g_engine;
  if (engine != "bullet" && engine != "ode" && engine != "mujoco") {
    std::fprintf(stderr, "physics_envelope: no engine %s (bullet, ode or mujoco)\n",
                 engine.c_str());
    return 1;
  }
  if (iterations < 0) {
    iterations = static_cast<int>(formation::PhysicsConfig{}.param(
        engine, engine == "ode" ? "ode_iterations"
                                : engine == "mujoco" ? "mujoco_iterations" : "solver_iterations"));
  }
  try {
    if (rate_table) {
      formation::RateTable(model);
    } else if (solver_table) {
      formation::SolverTable(model);
    } else {
      formation::StepTable(model, iterations);
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "physics_envelope: %s\n", error.what());
    return 1;
  }
  return 0;
}
