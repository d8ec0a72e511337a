#pragma once
// What a physics engine reads off one robot's body: the plain data every engine gives
// RigidBodyPlant (physics/rigid_plant.h) after a step.

#include <array>

namespace formation {

/// What an engine reads off one robot's body after a physics step (world frame).
struct BodyReading {
  double x = 0.0, y = 0.0;                     ///< axle midpoint [m]
  double vx = 0.0, vy = 0.0, vz = 0.0;         ///< velocity of the axle midpoint [m/s]
  double yaw = 0.0;                            ///< of the chassis x axis, wrapped [rad]
  double yaw_rate = 0.0;                       ///< chassis angular velocity about z [rad/s]
  double up_z = 1.0;                           ///< z component of the chassis z axis
  double com_height = 0.0;                     ///< of the chassis centre of mass [m]
  double wheel_left = 0.0, wheel_right = 0.0;  ///< joint rates, forward rolling positive [rad/s]
  bool torque_saturated = false;  ///< a wheel motor was at its torque limit in the step
};

/// The reading of a chassis whose centre of mass, at `com` in the chassis frame, is at
/// `position` with rotation `rotation` (row-major, chassis axes to the world's), `linear` and
/// `angular` velocity (both in the world frame). The wheels and saturation are left unread.
BodyReading ReadingAtCentreOfMass(const std::array<double, 3>& com, const double* position,
                                  const std::array<double, 9>& rotation, const double* linear,
                                  const double* angular);

}  // namespace formation
