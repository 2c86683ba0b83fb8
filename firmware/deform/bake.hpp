#pragma once
// The bake (paper §3.1, t1 in Table 1): from a rest mesh to a character cache.
//   Laplacian and mass -> eigenfields -> isolines and loops -> two-level interpolation (skin)
//   -> the solvers' precomputed sections (solver_data.hpp) -> cache file.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "firmware/deform/cache.hpp"
#include "firmware/deform/reduced_space.hpp"
#include "firmware/geometry/mesh.hpp"

namespace mimic::deform {

// Wall-clock seconds of one bake phase ("laplacian", "eigenfields", "isolines", "skin", ...).
struct BakePhase {
  std::string name;
  double seconds = 0.0;
};

struct BakeReport {
  std::vector<BakePhase> phases;
  double total_seconds = 0.0;
  // What was baked (filled by bake()).
  int vertices = 0;
  int faces = 0;
  int transforms = 0;         // T controls
  int crossed_triangles = 0;  // #C
  std::uint64_t cache_bytes = 0;
};

// Called as each phase starts (for a progress line on the terminal).
using BakeProgress = std::function<void(const std::string& phase)>;

// Builds the reduced space of `mesh` (checked with geometry::check_mesh first).
ReducedSpace build_reduced_space(const geometry::TriMesh& mesh, const ReducedSpaceOptions& options,
                                 BakeReport* report = nullptr, const BakeProgress& progress = {});

// The whole bake: builds the space, the standard sections (cache.hpp) and the solvers' sections
// (solver_data.hpp), and writes `cache_path` atomically.
//   source_hash  source_hash(mesh file, params) recorded in the header (stale-cache check)
BakeReport bake(const geometry::TriMesh& mesh, const ReducedSpaceOptions& options,
                std::uint64_t source_hash, const std::filesystem::path& cache_path,
                const BakeProgress& progress = {});

BakeParams bake_params(const ReducedSpaceOptions& options);

}  // namespace mimic::deform
