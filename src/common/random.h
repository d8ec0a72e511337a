#pragma once
// A small random generator whose state is one number (SplitMix64) and a spare normal, so that
// a stream is fixed by its seed and its index alone: a sweep case's draws, a link's losses, a
// robot's sensor noise are the same whatever ran before them. Uniform draws are exact integer
// arithmetic, the same on any machine; Normal() uses the project's own SinCos and glibc's
// log, which can differ in the last bit between CPUs with and without FMA.

#include <cmath>
#include <cstdint>

#include "common/fast_math.h"

namespace formation {

class SeededRandom {
 public:
  /// The stream `index` of `seed` (streams of one seed are independent).
  SeededRandom(std::uint64_t seed, std::uint64_t index)
      : state_(Mix(seed ^ Mix(0x5157454550ull + index))) {}
  /// In [0, 1), 53 random bits.
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  /// Standard normal (Box–Muller: each pair of uniforms gives two, the second kept for the
  /// next call, which halves the cost of sensor noise).
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - Uniform();  // (0, 1]
    const double u2 = Uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    double sin_angle = 0.0, cos_angle = 0.0;
    SinCos(2.0 * M_PI * u2, &sin_angle, &cos_angle);
    spare_ = radius * sin_angle;
    has_spare_ = true;
    return radius * cos_angle;
  }

 private:
  static std::uint64_t Mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  std::uint64_t Next() { return Mix(state_ += 0x9e3779b97f4a7c15ull); }
  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace formation
