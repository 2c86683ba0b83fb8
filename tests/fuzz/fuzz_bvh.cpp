// The BVH reader (simulate/bvh.hpp), and the poses of what it accepts.
#include <cstddef>
#include <cstdint>
#include <string>

#include "firmware/core/error.hpp"
#include "firmware/simulate/bvh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto clip =
        mimic::simulate::parse_bvh(std::string(reinterpret_cast<const char*>(data), size), "f");
    (void)mimic::simulate::bvh_pose(clip, 0.5);
  } catch (const mimic::Error&) {
  }
  return 0;
}
