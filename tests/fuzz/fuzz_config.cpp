// The TOML configuration, each file kind (config/config.hpp): the first byte picks appliance,
// character or preset (checked against a fixed character); every problem must be a diagnostic.
#include <cstddef>
#include <cstdint>

#include "firmware/config/config.hpp"
#include "firmware/core/error.hpp"
#include "tests/fuzz/fuzz_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  using namespace mimic::config;
  const auto path = mimic::fuzz::write_input("c.toml", data + 1, size - 1);
  const LoadOptions options = default_load_options();
  Diagnostics diag;
  try {
    switch (data[0] % 4) {
      case 0:
        read_appliance(path, options, diag);
        break;
      case 1:
        read_character(path, options, diag);
        break;
      case 2: {
        Character c;
        c.name = "fuzz";
        read_preset(path, c, options, diag);
        break;
      }
      default:
        config_kind(path);
        break;
    }
  } catch (const mimic::Error&) {
  }
  return 0;
}
