#include "common/fast_math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace formation {
namespace {

// A few units in the last place of values of magnitude <= 1.
constexpr double kAbsoluteTolerance = 4e-16;

TEST(FastMath, SinCosMatchesTheLibraryOverTheWholeRange) {
  std::mt19937_64 random(7);
  double worst = 0.0;
  for (const double range : {1.0, 4.0, 100.0, 1e4, 1e6}) {
    std::uniform_real_distribution<double> uniform(-range, range);
    for (int i = 0; i < 200000; ++i) {
      const double x = uniform(random);
      double s, c;
      SinCos(x, &s, &c);
      worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
    }
  }
  EXPECT_LT(worst, kAbsoluteTolerance);
}

TEST(FastMath, SinCosIsExactWhereItMatters) {
  double s, c;
  SinCos(0.0, &s, &c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
  for (int k = -8; k <= 8; ++k) {
    const double x = k * M_PI / 2;
    SinCos(x, &s, &c);
    EXPECT_NEAR(s, std::sin(x), kAbsoluteTolerance) << k;
    EXPECT_NEAR(c, std::cos(x), kAbsoluteTolerance) << k;
  }
  SinCos(1e-300, &s, &c);
  EXPECT_EQ(s, 1e-300);
}

TEST(FastMath, NonFiniteInputGivesNan) {
  double s, c;
  SinCos(std::numeric_limits<double>::quiet_NaN(), &s, &c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
  SinCos(std::numeric_limits<double>::infinity(), &s, &c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
  EXPECT_TRUE(std::isnan(Tanh(std::numeric_limits<double>::quiet_NaN())));
}

TEST(FastMath, TanhMatchesTheLibrary) {
  std::mt19937_64 random(11);
  double worst = 0.0;
  for (const double range : {1e-3, 0.5, 3.0, 30.0}) {
    std::uniform_real_distribution<double> uniform(-range, range);
    for (int i = 0; i < 200000; ++i) {
      const double x = uniform(random);
      worst = std::max(worst, std::abs(Tanh(x) - std::tanh(x)));
    }
  }
  EXPECT_LT(worst, kAbsoluteTolerance);
  EXPECT_EQ(Tanh(0.0), 0.0);
  EXPECT_EQ(Tanh(50.0), 1.0);
  EXPECT_EQ(Tanh(-1e300), -1.0);
  EXPECT_EQ(Tanh(std::numeric_limits<double>::infinity()), 1.0);
}

}  // namespace
}  // namespace formation
