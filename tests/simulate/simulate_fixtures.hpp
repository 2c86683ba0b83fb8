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
inline std::filesystem::path openiss_path() {
  return std::filesystem::path(MIMIC_SHARED_DATA_DIR) / "kinect/openiss-standing";
}

}  // namespace mimic::simulate::test
