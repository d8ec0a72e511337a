// SeededRandom's draws: the uniform and normal distributions they claim, streams fixed by
// (seed, index), and the ziggurat's table.

#include "common/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace formation {
namespace {

// Standard normal cumulative distribution.
double Phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

TEST(SeededRandom, NormalDrawsHaveTheStandardNormalDistribution) {
  constexpr int kDraws = 2000000;
  SeededRandom random(7, 3);
  // Bins of width 0.25 over [−5, 5], beyond on either side.
  constexpr int kBins = 40;
  std::vector<long> count(kBins + 2, 0);
  double sum = 0, sum2 = 0, sum4 = 0;
  for (int n = 0; n < kDraws; ++n) {
    const double x = random.Normal();
    ASSERT_TRUE(std::isfinite(x));
    sum += x, sum2 += x * x, sum4 += x * x * x * x;
    const int bin = x < -5 ? 0 : x >= 5 ? kBins + 1 : 1 + static_cast<int>((x + 5) / 0.25);
    ++count[std::min(bin, kBins)];
  }
  const double mean = sum / kDraws, variance = sum2 / kDraws - mean * mean;
  EXPECT_NEAR(mean, 0.0, 4.0 / std::sqrt(kDraws));
  EXPECT_NEAR(variance, 1.0, 4.0 * std::sqrt(2.0 / kDraws));
  EXPECT_NEAR(sum4 / kDraws, 3.0, 4.0 * std::sqrt(96.0 / kDraws));  // Var(x⁴) = 105 − 9
  // Pearson's χ² over the bins with at least 20 expected draws; 4σ above its mean.
  double chi2 = 0;
  int bins = 0;
  for (int b = 1; b <= kBins; ++b) {
    const double low = -5 + 0.25 * (b - 1);
    const double expected = kDraws * (Phi(low + 0.25) - Phi(low));
    if (expected < 20) continue;
    const double off = static_cast<double>(count[b]) - expected;
    chi2 += off * off / expected;
    ++bins;
  }
  EXPECT_LT(chi2, bins + 4 * std::sqrt(2.0 * bins)) << bins << " bins";
  // The tail beyond R = 3.4426 comes from its own sampler: its share must be right too.
  SeededRandom tail_random(11, 0);
  long beyond = 0;
  for (int n = 0; n < kDraws; ++n) beyond += std::abs(tail_random.Normal()) > 3.5;
  const double p = 2 * (1 - Phi(3.5));
  EXPECT_NEAR(static_cast<double>(beyond), kDraws * p, 4 * std::sqrt(kDraws * p));
}

TEST(SeededRandom, UniformDrawsFillTheUnitInterval) {
  SeededRandom random(1, 0);
  constexpr int kDraws = 1000000;
  std::vector<long> count(10, 0);
  for (int n = 0; n < kDraws; ++n) {
    const double u = random.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    ++count[static_cast<int>(u * 10)];
  }
  for (const long c : count) {
    EXPECT_NEAR(static_cast<double>(c), kDraws / 10, 4 * std::sqrt(kDraws * 0.09));
  }
}

TEST(SeededRandom, AStreamIsFixedByItsSeedAndIndex) {
  SeededRandom a(5, 2), b(5, 2), other_index(5, 3), other_seed(6, 2);
  for (int n = 0; n < 100; ++n) {
    const double x = a.Normal();
    EXPECT_EQ(x, b.Normal());
    EXPECT_NE(x, other_index.Normal());
    EXPECT_NE(x, other_seed.Normal());
  }
}

TEST(SeededRandom, ZigguratLayersHaveEqualAreas) {
  const ZigguratTable& table = Ziggurat();
  const auto f = [](double x) { return std::exp(-0.5 * x * x); };
  constexpr double kArea = 9.91256303526217e-3;
  EXPECT_NEAR(table.x[0] * f(table.x[1]), kArea, 1e-15);  // the base with its tail
  // R and V are given to 13 digits; the recursion carries that into the top layers, whose
  // areas are off by up to 1e-9 of V: a bias far below what any test of noise can see.
  for (int i = 1; i < 128; ++i) {
    EXPECT_NEAR(table.x[i] * (f(table.x[i + 1]) - f(table.x[i])), kArea, 2e-9 * kArea) << i;
  }
  EXPECT_EQ(table.x[128], 0.0);
}

}  // namespace
}  // namespace formation
