// The cache loader (deform/cache.hpp): header, section table, checksums, shapes, indices and
// values. Random bytes rarely pass the checksums, so the seeds are real caches and the fuzzer's
// XXH3 comparisons guide it; -use_value_profile=1 helps.
#include <cstddef>
#include <cstdint>

#include "firmware/core/error.hpp"
#include "firmware/deform/cache.hpp"
#include "tests/fuzz/fuzz_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = mimic::fuzz::write_input("c.cache", data, size);
  try {
    const auto cache = mimic::deform::CharacterCache::open(path);
    (void)cache.skin();
  } catch (const mimic::Error&) {
  }
  return 0;
}
