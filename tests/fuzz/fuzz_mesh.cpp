// The mesh import and its checks (geometry/import.hpp: our OFF reader, the header counts checked
// before assimp, assimp, the weld and the bake's checks). The first byte picks the format.
#include <cstddef>
#include <cstdint>

#include "firmware/core/error.hpp"
#include "firmware/geometry/import.hpp"
#include "tests/fuzz/fuzz_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kNames[] = {"m.off", "m.ply", "m.stl", "m.obj", "m.glb", "m.gltf"};
  const char* name = kNames[data[0] % 6];
  const auto path = mimic::fuzz::write_input(name, data + 1, size - 1);
  try {
    mimic::geometry::import_mesh(path);
  } catch (const mimic::Error&) {
  }
  return 0;
}
