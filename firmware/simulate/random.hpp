#pragma once
// The simulator's random numbers: mimic::Random (firmware/core/random.hpp), the same sequence on
// every platform, and its sub-streams.
#include <cstdint>

#include "firmware/core/random.hpp"

namespace mimic::simulate {

using mimic::Random;

// A seed for the k-th stream of `seed` (keyframes, people, ...), so streams do not overlap.
inline std::uint64_t substream(std::uint64_t seed, std::uint64_t k) {
  return splitmix64(seed ^ (0xd1b54a32d192ed03ULL * (k + 1)));
}

}  // namespace mimic::simulate
