#pragma once
// Shared by the simulator's tests: where the inputs are. The BVH clips come from Debian's
// assimp-testmodels and man.off from the build's samples (both installed by the build's
// dependencies, so a missing one is a failure, not a skip); openiss-standing is the team's shared
// data (skipped when absent).
#include <filesystem>
#include <string>

#include "firmware/geometry/mesh.hpp"
#include "firmware/geometry/mesh_io.hpp"

namespace mimic::simulate::test {

inline std::filesystem::path bvh_path(const std::string& name) {
  return std::filesystem::path("/usr/share/assimp/models/BVH") / name;
}
inline std::filesystem::path man_path() {
  return std::filesystem::path(MIMIC_SAMPLES_DIR) / "meshes/man.off";
}
inline const geometry::TriMesh& man() {
  static const geometry::TriMesh mesh = geometry::read_off(man_path());  // read once per process
  return mesh;
}
// A sample mesh by file name (<build>/samples/meshes).
inline std::filesystem::path sample_path(const std::string& name) {
  return std::filesystem::path(MIMIC_SAMPLES_DIR) / "meshes" / name;
}
// human.off and human-blend.off are converted from assimp-testmodels by the host's `mimic mesh
// convert` (the samples target): a cross build has no host tool and so neither, and its tests
// that need them skip, saying so; a host build without them fails.
inline bool converted_samples_missing() {
  return !std::filesystem::exists(sample_path("human.off")) ||
         !std::filesystem::exists(sample_path("human-blend.off"));
}
#define MIMIC_NEED_CONVERTED_SAMPLES()                                                      \
  do {                                                                                      \
    if (::mimic::simulate::test::converted_samples_missing()) {                             \
      if (std::string(MIMIC_TEST_EMULATOR).empty())                                         \
        FAIL() << "human.off / human-blend.off missing in " MIMIC_SAMPLES_DIR               \
                  "/meshes: build the samples target";                                      \
      GTEST_SKIP() << "no human.off / human-blend.off: a cross build has no host mimic to " \
                      "convert them";                                                       \
    }                                                                                       \
  } while (false)

inline std::filesystem::path openiss_path() {
  return std::filesystem::path(MIMIC_SHARED_DATA_DIR) / "kinect/openiss-standing";
}

}  // namespace mimic::simulate::test
