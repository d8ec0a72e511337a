#pragma once
// A small random generator whose state is one number (SplitMix64), so that a stream is fixed by
// its seed and its index alone: a sweep case's draws, a link's losses, a robot's sensor noise
// are the same whatever ran before them. Uniform draws are exact integer arithmetic, the same on
// any machine. Normal() is a ziggurat (Marsaglia and Tsang 2000, with Doornik's 2005 use of
// separate bits for the layer): 98.8 % of draws are one multiplication by a constant of the
// table, the same bits on any machine; the rest use glibc's exp and log, which can differ in the
// last bit between CPUs with and without FMA.

#include <cmath>
#include <cstdint>

namespace formation {

/// The ziggurat's 128 layers of equal area under exp(−x²/2): layer i spans [0, x[i]], x[0] the
/// width the base layer would have with its tail, x[1] = R = 3.4426..., x[128] = 0.
struct ZigguratTable {
  double x[129];
  double ratio[128];  ///< x[i + 1] / x[i]: below it a draw lies inside layer i + 1
};
extern const ZigguratTable kZiggurat;
inline const ZigguratTable& Ziggurat() { return kZiggurat; }

class SeededRandom {
 public:
  /// The stream `index` of `seed` (streams of one seed are independent).
  SeededRandom(std::uint64_t seed, std::uint64_t index)
      : state_(Mix(seed ^ Mix(0x5157454550ull + index))) {}
  /// In [0, 1), 53 random bits.
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  /// Standard normal.
  double Normal() {
    const ZigguratTable& table = Ziggurat();
    for (;;) {
      const std::uint64_t bits = Next();
      const int layer = static_cast<int>(bits & 127);
      // The sign and position from the top 53 bits, the layer from the lowest 7.
      const double u = static_cast<double>(bits >> 11) * 0x1.0p-52 - 1.0;  // [−1, 1), exact
      if (std::abs(u) < table.ratio[layer]) return u * table.x[layer];
      if (layer == 0) return Tail(u < 0.0);
      // In the wedge between the layer's rectangle and the curve: accept under the curve.
      const double x = u * table.x[layer];
      const double below = std::exp(-0.5 * (table.x[layer] * table.x[layer] - x * x));
      const double above = std::exp(-0.5 * (table.x[layer + 1] * table.x[layer + 1] - x * x));
      if (above + Uniform() * (below - above) < 1.0) return x;
    }
  }

 private:
  static std::uint64_t Mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  std::uint64_t Next() { return Mix(state_ += 0x9e3779b97f4a7c15ull); }
  // Beyond R (Marsaglia 1964).
  double Tail(bool negative) {
    const double r = Ziggurat().x[1];
    double x, y;
    do {
      x = std::log(1.0 - Uniform()) / r;
      y = std::log(1.0 - Uniform());
    } while (-2.0 * y < x * x);
    return negative ? x - r : r - x;
  }
  std::uint64_t state_;
};

}  // namespace formation
