// truth.csv (simulate/truth_csv.hpp).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "firmware/core/error.hpp"
#include "firmware/simulate/truth_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    mimic::simulate::parse_truth_csv(std::string_view(reinterpret_cast<const char*>(data), size),
                                     "truth.csv");
  } catch (const mimic::Error&) {
  }
  return 0;
}
