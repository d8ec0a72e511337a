#include "sim/sensors.h"

namespace formation {

Sensors::Sensors(const Scene& scene) {
  for (const RobotSpec& robot : scene.robots) {
    sensing_.push_back(robot.sensing);
    if (!robot.sensing.exact()) exact_ = false;
  }
}

std::vector<SeededRandom> Sensors::InitialState() const {
  std::vector<SeededRandom> random;
  for (size_t i = 0; i < sensing_.size(); ++i) {
    // One stream per robot: its index within the seed.
    random.emplace_back(static_cast<std::uint64_t>(sensing_[i].seed), i);
  }
  return random;
}

void Sensors::Measure(const RobotStates& truth, std::vector<SeededRandom>* random,
                      RobotStates* measured) const {
  *measured = truth;
  for (size_t i = 0; i < sensing_.size(); ++i) {
    const SensingParams& s = sensing_[i];
    SeededRandom& r = (*random)[i];
    // Drawn only for the noisy measurements, always in this order.
    if (s.position > 0.0) {
      measured->x[i] += s.position * r.Normal();
      measured->y[i] += s.position * r.Normal();
    }
    if (s.heading > 0.0) measured->theta[i] += s.heading * r.Normal();
    if (s.speed > 0.0) measured->v[i] += s.speed * r.Normal();
  }
}

void Sensors::MeasureRates(int begin, int end, std::vector<SeededRandom>* random,
                           std::vector<double>* rates) const {
  for (int i = begin; i < end; ++i) {
    const double deviation = sensing_[static_cast<size_t>(i)].heading_rate;
    if (deviation > 0.0) (*rates)[i] += deviation * (*random)[static_cast<size_t>(i)].Normal();
  }
}

}  // namespace formation
