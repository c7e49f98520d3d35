#pragma once
// A seeded random source whose draws are identical on every platform.
// std::uniform_real_distribution is implementation-defined, so the conversion
// from the (standard-specified) mt19937_64 bits to doubles is done here.
#include <cmath>
#include <cstdint>
#include <random>

namespace treevo {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  std::uint64_t next() { return engine_(); }

  // Uniform in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  double uniform(double low, double high) { return low + (high - low) * uniform01(); }

  // Standard normal (Box-Muller, from two uniforms; log and cos are libm's).
  double normal() {
    const double u = 1.0 - uniform01();  // in (0, 1]: log(u) is finite
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * uniform01());
  }

 private:
  std::mt19937_64 engine_;
};

// A seed from the operating system, for callers that asked for no seed.
std::uint64_t entropy_seed();

}  // namespace treevo
