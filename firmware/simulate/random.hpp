#pragma once
// The simulator's random numbers: splitmix64, fast, and the same sequence on every platform and
// standard library (std's distributions are not), so a seed makes the same recording everywhere.
#include <cstdint>

namespace mimic::simulate {

class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1), 53 bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform in 0 .. n - 1 (n > 0).
  int below(int n) { return static_cast<int>(uniform() * n); }
  bool chance(double p) { return uniform() < p; }

 private:
  std::uint64_t state_;
};

// A seed for the k-th stream of `seed` (keyframes, people, ...), so streams do not overlap.
inline std::uint64_t substream(std::uint64_t seed, std::uint64_t k) {
  Random r(seed ^ (0xd1b54a32d192ed03ULL * (k + 1)));
  return r.next();
}

}  // namespace mimic::simulate
