#pragma once
// The quality reference of the reduced solvers: a converged full-space ARAP deformation
// (Sorkine & Alexa 2007, per-vertex one-ring rotations, cotangent weights clamped to be positive)
// on the same handles and targets. Far too slow for a frame; it is what "as rigid as possible"
// means on this mesh, so the reduced solvers' energies are reported relative to it.
//
// Constraints: a handle's centroid (not each of its vertices) is pulled to its target by a stiff
// quadratic penalty (1e6 times the mean Laplacian diagonal), so the handle may turn about its
// centroid exactly as in the reduced solvers; the remaining residual is ~1e-7 of the bbox diagonal.
// Local/global iterations run until the energy changes by less than `tolerance` relatively, or
// `max_iterations`; the sparse system is factored once (Eigen SimplicialLDLT).
#include <cstdint>
#include <filesystem>
#include <span>

#include <Eigen/Core>

#include "firmware/deform/solver.hpp"
#include "firmware/geometry/mesh.hpp"

namespace mimic::deform {

struct ArapReferenceOptions {
  int max_iterations = 1000;
  double tolerance = 1e-6;  // relative energy change between iterations
};

struct ArapReferenceResult {
  geometry::Vertices X;  // #V by 3 deformed positions
  double energy = 0.0;   // arap_energy(rest, X) with clamped weights (quality.hpp)
  int iterations = 0;
  bool converged = false;  // false: stopped at max_iterations
};

// Inputs:
//   rest     V #V by 3, F #F by 3
//   handles  m vertex sets
//   targets  m by 3 centroid targets
//   initial  #V by 3 start (e.g. the previous pose's result), or empty for the rest pose
ArapReferenceResult arap_reference(const geometry::TriMesh& rest, std::span<const Handle> handles,
                                   const Eigen::Matrix<double, Eigen::Dynamic, 3>& targets,
                                   const geometry::Vertices& initial = {},
                                   const ArapReferenceOptions& options = {});

// A key that identifies one reference problem (mesh, handles, targets, options): xxh64 of them.
std::uint64_t arap_reference_key(const geometry::TriMesh& rest, std::span<const Handle> handles,
                                 const Eigen::Matrix<double, Eigen::Dynamic, 3>& targets,
                                 const ArapReferenceOptions& options = {});

// The reference through a file cache in `dir` (created if missing): arap-<key>.ref holds a
// converged result, checked (magic, version, key, size, checksum) before use; it is computed and
// written atomically when absent, and a corrupt or foreign one is reported (a warning naming it)
// and replaced.
ArapReferenceResult cached_arap_reference(const std::filesystem::path& dir,
                                          const geometry::TriMesh& rest,
                                          std::span<const Handle> handles,
                                          const Eigen::Matrix<double, Eigen::Dynamic, 3>& targets,
                                          const ArapReferenceOptions& options = {});

}  // namespace mimic::deform
