#pragma once
// Random numbers that are the same on every platform and standard library (std's distributions
// are not), so a seed makes the same recording, training set or forest everywhere: splitmix64
// (Steele, Lea and Flood 2014), fast and well mixed.
#include <cstdint>

namespace mimic {

// splitmix64's output for the state `x`: a well-mixed 64-bit value (seeds of sub-streams, hashes).
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  std::uint64_t z = x + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    const std::uint64_t z = splitmix64(state_);
    state_ += 0x9e3779b97f4a7c15ULL;
    return z;
  }
  // Uniform in [0, 1), 53 bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform in 0 .. n - 1 (n > 0).
  template <class Int>
  Int below(Int n) {
    return static_cast<Int>(uniform() * static_cast<double>(n));
  }
  bool chance(double p) { return uniform() < p; }
  // Uniform in [0, 1), 24 bits: a float's worth, for per-pixel noise.
  float uniform_float() { return static_cast<float>(next() >> 40) * 0x1.0p-24f; }
  // Zero mean, unit variance, nearly normal: the Irwin-Hall sum of four 16-bit uniforms from one
  // draw, |x| < 3.47; cheap enough for every pixel of every frame.
  float near_normal_float() {
    const std::uint64_t r = next();
    float sum = 0;
    for (int k = 0; k < 4; ++k) sum += static_cast<float>((r >> (16 * k)) & 0xffff);
    return (sum * (1.0f / 65536.0f) - 2.0f) * 1.7320508f;
  }

 private:
  std::uint64_t state_;
};

}  // namespace mimic
