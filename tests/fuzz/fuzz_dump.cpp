// The fakenect dump reader (capture/fakenect_dump.hpp): INDEX.txt and the frame files. The input
// is INDEX.txt's text, then after a NUL byte the bytes every listed file gets.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include "firmware/capture/fakenect_dump.hpp"
#include "firmware/core/error.hpp"
#include "tests/fuzz/fuzz_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  const auto* nul = static_cast<const std::uint8_t*>(std::memchr(data, 0, size));
  const std::size_t index_size = nul ? static_cast<std::size_t>(nul - data) : size;
  const fs::path dir = mimic::fuzz::scratch_dir() / "dump";
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir, ec);
  const fs::path index = mimic::fuzz::write_input("dump/INDEX.txt", data, index_size);
  // Every plain name the index lists gets the frame bytes (at most 16 files).
  const std::string text(reinterpret_cast<const char*>(data), index_size);
  const std::uint8_t* frame = nul ? nul + 1 : data + size;
  const std::size_t frame_size = static_cast<std::size_t>(data + size - frame);
  std::size_t start = 0;
  for (int files = 0; start < text.size() && files < 16; ++files) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string name = text.substr(start, end - start);
    start = end + 1;
    if (name.empty() || name.find('/') != std::string::npos || name == "." || name == ".." ||
        name == "INDEX.txt" || name.find('\0') != std::string::npos || name.size() > 200)
      continue;
    mimic::fuzz::write_input("dump/" + name, frame, frame_size);
  }
  (void)index;
  try {
    mimic::capture::validate_dump(dir);
  } catch (const mimic::Error&) {
  }
  return 0;
}
