// The sense stage: noise of the configured deviation, zero mean, repeatable from its seed.

#include "sim/sensors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "scene/scene_loader.h"
#include "test_scenes.h"

namespace formation {
namespace {

Scene Noisy(const std::string& sensing) {
  return ParseScene(testing::TwoRobotsYaml("sensing: " + sensing), "noisy.yaml");
}

struct Moments {
  double mean = 0.0;
  double std = 0.0;
};

// Mean and standard deviation over n measurements of a robot at rest at the origin.
Moments XNoise(const Scene& scene, int n, int robot = 1) {
  const Sensors sensors(scene);
  std::vector<SeededRandom> random = sensors.InitialState();
  RobotStates truth, measured;
  truth.Resize(2);
  double sum = 0.0, square = 0.0;
  for (int k = 0; k < n; ++k) {
    sensors.Measure(truth, &random, &measured);
    sum += measured.x[robot];
    square += measured.x[robot] * measured.x[robot];
  }
  Moments m;
  m.mean = sum / n;
  m.std = std::sqrt(square / n - m.mean * m.mean);
  return m;
}

TEST(Sensors, NoiseHasTheConfiguredDeviationAndZeroMean) {
  const int n = 40000;
  const Moments m = XNoise(Noisy("{position: 0.01, heading: 0.005}"), n);
  EXPECT_NEAR(m.mean, 0.0, 4 * 0.01 / std::sqrt(n));
  EXPECT_NEAR(m.std, 0.01, 0.01 * 4 / std::sqrt(2.0 * n));  // σ of the sample σ ≈ σ/√(2n)
}

TEST(Sensors, TheSameSeedRepeatsAndAnotherDoesNot) {
  EXPECT_EQ(XNoise(Noisy("{position: 0.01, seed: 4}"), 100).mean,
            XNoise(Noisy("{position: 0.01, seed: 4}"), 100).mean);
  EXPECT_NE(XNoise(Noisy("{position: 0.01, seed: 4}"), 100).mean,
            XNoise(Noisy("{position: 0.01, seed: 5}"), 100).mean);
  // Each robot has its own stream.
  EXPECT_NE(XNoise(Noisy("{position: 0.01}"), 100, 0).mean,
            XNoise(Noisy("{position: 0.01}"), 100, 1).mean);
}

TEST(Sensors, HeadingRateNoiseIsAddedToTheMeasuredRate) {
  const Scene scene = Noisy("{heading_rate: 0.1}");
  const Sensors sensors(scene);
  EXPECT_FALSE(sensors.exact());
  std::vector<SeededRandom> random = sensors.InitialState();
  std::vector<double> rates(2, 1.0);
  sensors.MeasureRates(0, 1, &random, &rates);
  EXPECT_NE(rates[0], 1.0);
  EXPECT_EQ(rates[1], 1.0);  // outside [begin, end)
  EXPECT_TRUE(Sensors(Noisy("{}")).exact());
}

}  // namespace
}  // namespace formation
