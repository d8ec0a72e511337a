#include "physics/body_reading.h"

#include <cmath>

namespace formation {

BodyReading ReadingAtCentreOfMass(const std::array<double, 3>& com, const double* position,
                                  const std::array<double, 9>& m, const double* linear,
                                  const double* angular) {
  const double* p = position;
  const double* v = linear;
  const double* w = angular;
  // From the centre of mass to the axle midpoint, in the world frame.
  const double to_axle[3] = {-(m[0] * com[0] + m[1] * com[1] + m[2] * com[2]),
                             -(m[3] * com[0] + m[4] * com[1] + m[5] * com[2]),
                             -(m[6] * com[0] + m[7] * com[1] + m[8] * com[2])};
  BodyReading reading;
  reading.x = p[0] + to_axle[0];
  reading.y = p[1] + to_axle[1];
  reading.vx = v[0] + (w[1] * to_axle[2] - w[2] * to_axle[1]);
  reading.vy = v[1] + (w[2] * to_axle[0] - w[0] * to_axle[2]);
  reading.vz = v[2] + (w[0] * to_axle[1] - w[1] * to_axle[0]);
  reading.yaw = std::atan2(m[3], m[0]);
  reading.yaw_rate = w[2];
  reading.up_z = m[8];
  reading.com_height = p[2];
  return reading;
}

}  // namespace formation
