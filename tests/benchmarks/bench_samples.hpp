#pragma once
// Sample meshes for the benchmarks: the build tree's samples (the `samples` target); the 104k
// armadillo is subdivided here when armadillo-fine.off has not been made yet.
#include <filesystem>
#include <string>

#include "firmware/geometry/mesh_io.hpp"
#include "firmware/geometry/subdivide.hpp"

namespace mimic::bench {

inline std::filesystem::path sample_path(const std::string& name) {
  return std::filesystem::path(MIMIC_SAMPLES_DIR) / "meshes" / (name + ".off");
}

// Throws mimic::Error naming the file when the samples are missing (build the `samples` target).
inline geometry::TriMesh sample_mesh(const std::string& name) {
  if (name == "armadillo-fine" && !std::filesystem::exists(sample_path(name)))
    return geometry::loop_subdivide(geometry::read_off(sample_path("armadillo")));
  return geometry::read_off(sample_path(name));
}

}  // namespace mimic::bench
