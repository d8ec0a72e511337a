#pragma once
// The low-level tracker: what turns the formation layer's (Vc, θc) into wheel speed targets so
// that a rigid body's forward speed V and heading θ follow the paper's lag model
//
//   V̇_m = λv (Vc − V_m) + w_v(t),   θ̇_m = λθ (θc − θ_m) + w_θ(t).
//
// The model state (V_m, θ_m) is integrated exactly over each physics step (command and
// disturbance held). The body is then asked for the model's speed and heading rate, plus a
// pull onto the model's state:
//
//   v_target = V_m + k_v (V_m − V),   ω_target = θ̇_m + k_θ (θ_m − θ)
//   wheel targets (rad/s): left = (v − ω b/2)/r, right = (v + ω b/2)/r
//
// scaled together (same turn radius) when one exceeds the motor's speed limit. The wheel
// motors (velocity servos with a torque limit) realise the targets. When the body cannot
// follow (motor or friction limits), the model is kept within a band of the body (anti-windup),
// so that it does not run away from a robot that cannot keep up. No engine here.

#include "model/robot_model.h"
#include "scene/scene.h"

namespace formation {

/// The lag model's state for one robot.
struct LagModelState {
  double v = 0.0;      ///< V_m [m/s]
  double theta = 0.0;  ///< θ_m [rad], continuous
};

/// Wheel speed targets for one physics step.
struct WheelTargets {
  double left = 0.0;       ///< [rad/s]
  double right = 0.0;      ///< [rad/s]
  bool saturated = false;  ///< a target was scaled down to the motor's speed limit
};

/// Advances the lag model by h [s] under a held command and held disturbance, exactly.
LagModelState AdvanceLagModel(const LagModelState& model, const LagParams& lag, double v_cmd,
                              double theta_cmd, double w_v, double w_theta, double h);

/// Wheel targets that make a body at speed `body_v` and heading `body_theta` follow `model`,
/// whose heading rate is `model_heading_rate` [rad/s].
WheelTargets TrackModel(const LagModelState& model, double model_heading_rate, double body_v,
                        double body_theta, const RobotModel& robot);

/// Keeps the model within the anti-windup band around the body: |V_m − V| <= 1 m/s and
/// |θ_m − θ| <= 0.5 rad.
LagModelState ClampToBody(const LagModelState& model, double body_v, double body_theta);

}  // namespace formation
