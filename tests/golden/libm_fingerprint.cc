// Prints a hash of what this host's libm computes for the functions the physics engines call
// (Bullet and ODE use glibc's sin, cos, atan2, exp ...). glibc picks each function's variant
// by the CPU's features (with FMA or without), and the variants differ in the last bit on
// rare arguments, which a contact-rich run then grows into other bytes. Two hosts with the
// same fingerprint give the physics goldens to the byte; golden_test.cc compares the
// trajectories of any other host within a tolerance instead.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

int main() {
  std::uint64_t hash = 14695981039346656037ull;
  std::uint64_t state = 88172645463325252ull;  // xorshift64: the same arguments everywhere
  for (int i = 0; i < 200000; ++i) {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    const double x = static_cast<double>(state >> 11) * 0x1p-53 * 40.0 - 20.0;
    const double unit = std::fmod(x, 1.0);
    const double values[] = {std::sin(x),       std::cos(x),
                             std::tan(x * 0.07), std::exp(x),
                             std::exp2(x),      std::log(std::fabs(x) + 1e-3),
                             std::log2(std::fabs(x) + 1.0), std::pow(std::fabs(x), 0.37),
                             std::atan(x),      std::atan2(x, 1.5),
                             std::asin(unit),   std::acos(unit)};
    for (const double value : values) {
      std::uint64_t bits;
      std::memcpy(&bits, &value, sizeof(bits));
      for (int byte = 0; byte < 8; ++byte) {
        hash ^= (bits >> (8 * byte)) & 0xff;
        hash *= 1099511628211ull;
      }
    }
  }
  std::printf("%016llx\n", static_cast<unsigned long long>(hash));
  return 0;
}
