#pragma once
// The paper's lag model as a robot realises it: drives one robot alone through speed and
// heading steps on a backend and fits eq. (1)'s first-order lags to what its body does
// (`formation identify`), and warns when a scene asks more of a model than it was found to do.

#include <limits>
#include <string>
#include <vector>

#include "model/robot_model.h"
#include "run/backends.h"
#include "scene/scene.h"

namespace formation {

/// A body follows a lag when its RMS departure from it, over five time constants of the lag,
/// is within this share of the step.
constexpr double kFollowedShare = 0.05;

/// One step response: the command held from a steady start, and the fits.
struct StepResponse {
  bool heading = false;          ///< a heading step at rest, else a speed step from rest
  double size = 0.0;             ///< [m/s] or [rad]
  double lambda_request = 0.0;   ///< the lag the robot was driven with [1/s]
  std::vector<double> t, body;   ///< from the step [s]; the body's V [m/s] or θ [rad]
  double lambda_fit = 0.0;       ///< the first-order lag closest to the body [1/s]
  /// RMS departures, shares of the step over five time constants of each lag: from that fit,
  /// and from the lag it was driven with.
  double rms_fit = 0.0;
  double rms_request = 0.0;
};

/// One rung of the ladder of lags a physics robot is driven with.
struct LadderRung {
  double lambda_request = 0.0;  ///< [1/s]
  /// The reference speed and heading steps' departures, shares of the step; NaN where the
  /// ladder had stopped climbing for that step.
  double speed_share = std::numeric_limits<double>::quiet_NaN();
  double heading_share = std::numeric_limits<double>::quiet_NaN();
};

struct IdentifyRequest {
  std::string model;             ///< model file (YAML or URDF)
  ModelSettings model_settings;  ///< a scene's keys under model: (URDF robots)
  std::vector<std::string> model_path;  ///< a URDF's package:// folders (Scene::model_path)
  std::string backend = "bullet";
  /// The lags to drive the robot with (the ideal backend: the robot's own lags); 0 = climb a
  /// ladder of lags and keep the fastest the robot follows (a physics backend).
  double lambda_v = 0.0, lambda_theta = 0.0;
  double dt = 0.001;             ///< control period [s]
  PhysicsConfig physics;         ///< rate, solver, floor friction
  double step_seconds = 3.0;     ///< each response [s]
};

struct Identification {
  std::string model, model_name, backend;
  double top_speed = 0.0;            ///< the model's wheels at max_speed [m/s]
  double top_yaw_rate = 0.0;         ///< the model's, in place [rad/s]
  double reference_speed = 0.0;      ///< the speed step the ladder judges by [m/s]
  double reference_heading = 1.0;    ///< the heading step it judges by [rad]
  double lambda_v = 0.0, lambda_theta = 0.0;  ///< fitted on the reference steps [1/s]
  double request_v = 0.0, request_theta = 0.0;  ///< the lags they were realised at [1/s]
  /// Top speed reached under a command 1.5 times the model's [m/s], and the top yaw rate turning
  /// in place [rad/s]; infinite on a backend without limits (the ideal model).
  double v_max = 0.0;
  double omega_max = 0.0;
  double largest_speed_step = 0.0;    ///< followed within 5 % at request_v [m/s]
  double largest_heading_step = 0.0;  ///< followed within 5 % at request_theta [rad]
  std::vector<LadderRung> ladder;     ///< empty when the lags were given
  std::vector<StepResponse> steps;    ///< speed, then heading steps of each size
};

/// What each physics backend says of a robot on `model` alone, at rest at the origin under
/// the paper's lags (10/s), as a run's start checks and the scene warnings' step responses
/// say it: "" where the backend takes it, else why it refuses (a body that goes non-finite,
/// that flips). `validate` of a URDF alone and of a scene refuse a model no backend takes.
std::vector<std::pair<std::string, std::string>> ModelRefusals(
    const std::string& model, const ModelSettings& settings,
    const std::vector<std::string>& model_path = {});

/// Refuses (InputError naming `what`, e.g. "--lambda-v") a lag to drive a robot with that is
/// not a number in (0, 1e6] 1/s, as a scene's lags are, or that is faster than a control
/// period of `dt` resolves (a time constant shorter than kSamplesPerTimeConstant steps).
void CheckIdentifyLag(const std::string& what, double lambda, double dt);
/// The fewest control steps in a time constant whose lag identify fits.
constexpr double kSamplesPerTimeConstant = 5.0;

/// Drives the robot and fits. `progress` (may be null) gets each response's name as it starts.
/// Throws InputError for a model that does not load or an unknown backend, for given lags
/// CheckIdentifyLag refuses, and for a body that did not move or whose response is no
/// first-order lag within the lags searched: nothing is fitted that the body did not show.
Identification IdentifyRobot(const IdentifyRequest& request,
                             const std::function<void(const std::string&)>& progress = nullptr);

/// A robot:/controller: block for a scene, with comments.
std::string IdentifiedSceneBlock(const Identification& identification);

/// What a scene's robot asks of its model, checked on a backend: the reference steps at the
/// robot's lags and the limits reached.
struct RealisedLagCheck {
  double speed_step = 0.0;      ///< half of the smaller of top speed and controller.v_max [m/s]
  double speed_share = 0.0;     ///< its RMS departure from the lag, share of the step
  double heading_share = 0.0;   ///< a 1 rad heading step's
  double v_max = 0.0;           ///< the top speed reached [m/s]
  double omega_max = 0.0;       ///< the yaw rate in place reached [rad/s]
};

/// Four short responses of `robot`'s model on `backend` (a physics engine) with the scene's
/// control period and physics settings; not cached.
RealisedLagCheck CheckRealisedLags(const RobotSpec& robot, const RobotModel& model,
                                   const Scene& scene, const Backend& backend);

/// Where `scene` asks more of its robots' models than `backend` realises: robot lags whose
/// reference steps depart more than 5 % from the lag, command limits above the identified top
/// speed or yaw rate. Each distinct model, lags and physics settings is identified once per
/// process (four short responses). None for a backend that is not a physics engine.
std::vector<std::string> RealisedLagWarnings(const Scene& scene, const Backend& backend);

}  // namespace formation
