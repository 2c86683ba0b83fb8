#pragma once
// The runtime deformation solver (paper §3.4) as precomputed data and free functions, after
// libigl's arap_precomputation / arap_solve. `paper` and `arap` are one algorithm, a local/global
// alternation on the quadratic of solver_data.hpp, over different precomputed sections of the
// cache (SolverKind picks them). Four steps, each with its own lifetime:
//
//   solver_sections(cache, kind)        per character: the kind's sections of the mapped cache,
//                                       used in place (no copy), shapes checked
//   precompute_handles(sections, H)     per handle set: A = A0 + h U U^T factored (Cholesky) and
//                                       every per-frame product folded into small dense matrices
//   make_solve_state(system)            per run: the warm start and the frame's buffers
//   solve(system, state, C, transforms) per frame: handle targets -> the T control transforms of
//                                       the blend skin (X = W R); allocates nothing
//
// Shapes: T control transforms, k rotations (paper: one per isovalue; arap: one per cluster),
// m handles.
//   targets     m by 3 handle-centroid targets, model coordinates
//   transforms  T by 12 floats, the BlendSkin layout (blend.hpp)
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "firmware/deform/blend.hpp"
#include "firmware/deform/solver_kind.hpp"

namespace mimic::deform {

class CharacterCache;  // a loaded, validated, memory-mapped bake (cache.hpp)

using Targets = Eigen::Matrix<double, Eigen::Dynamic, 3>;  // m by 3

// One handle: a set of mesh vertices whose centroid is pulled to a target position.
struct Handle {
  std::vector<int> vertices;
};

struct SolverOptions {
  int iterations = 0;  // local/global iterations a frame (Eq. 9); 0: default_iterations(kind)
  // w in E(R)/E0 + w^2 |Phi W R - C|^2 / d^2 (E0 the rest-normalized energy, d the bbox
  // diagonal): large, so the handles are nearly hard constraints (residual well under 0.5 % of d).
  double handle_weight = 30.0;
};

// Per character: what the cache holds for one solver kind. Points into the cache's mapping: valid
// while the CharacterCache lives (moving the cache keeps it valid).
struct SolverSections {
  SolverKind kind = kDefaultSolver;
  int iterations = 0;          // resolved (>= 1)
  double handle_scale = 0.0;   // h = w^2 / d^2
  BlendSkin skin;              // W, for the handle rows U = (Phi W)^T
  int transforms = 0;          // T
  int rotations = 0;           // k
  std::span<const double> A0;  // 4T by 4T, row-major
  std::span<const double> K;   // 4T by 3k, row-major
  std::span<const double> G;   // 4T by 3k, row-major
};

// The cache section "solver.<solver>.<part>" (part A0, K or G; solver_data.hpp writes them).
std::string solver_section(std::string_view solver, std::string_view part);

// Throws mimic::Error naming the cache and the section when a section is missing or misshapen,
// or the options are out of range.
SolverSections solver_sections(const CharacterCache& cache, SolverKind kind,
                               const SolverOptions& options = {});

using RowMatrixXfS = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using MatrixX3fS = Eigen::Matrix<float, Eigen::Dynamic, 3>;

// Per handle set: the factored system, folded so that a frame never touches A, the vertices or
// the crossed triangles (solver.cpp has the algebra). Owns its matrices; about (4T + 3k) 3k
// floats, independent of #V.
struct HandleSystem {
  SolverKind kind = kDefaultSolver;
  int iterations = 0;
  int transforms = 0;  // T
  int rotations = 0;   // k
  int handles = 0;     // m
  RowMatrixXfS M1;     // 4T by 3k   R = M1 r + M2 C + m0
  Eigen::MatrixXf M2;  // 4T by m
  MatrixX3fS m0;       // 4T by 3
  RowMatrixXfS P;      // 3k by 3k   S = P r + Q C + p0
  Eigen::MatrixXd Q;   // 3k by m    (double: the targets stay double until the offset is formed)
  Targets p0;          // 3k by 3
};

// Factors the system for `handles` (vertex indices of the cache's mesh; an empty set is allowed
// and keeps the rest pose). Throws mimic::Error for a handle without vertices or with a vertex out
// of range, or a system that cannot be factored.
HandleSystem precompute_handles(const SolverSections& sections, std::span<const Handle> handles);

// Per run: the rotations of the last frame (the next frame's warm start) and every buffer a frame
// writes, sized once for its system.
struct SolveState {
  std::vector<Eigen::Quaterniond> rotations;  // k
  MatrixX3fS r;                               // 3k by 3, block j = R_j^T
  MatrixX3fS S;                               // 3k by 3, block j = rotation j's covariance
  MatrixX3fS offset;                          // 3k by 3, Q C + p0 of this frame
  Targets offset_d;                           // 3k by 3, the same before the cast
  MatrixX3fS targets;                         // m by 3, this frame's targets in float
  MatrixX3fS R;                               // 4T by 3, the transforms before the re-layout
};

// A state at the rest pose for `system`.
SolveState make_solve_state(const HandleSystem& system);

// Back to the rest pose: identity rotations as the warm start. Allocates nothing.
void reset(SolveState& state);

// One frame: system.iterations local/global iterations from the state's rotations, then the
// transforms. Allocates nothing. Throws mimic::Error when targets, state or transforms do not
// have the system's shapes.
void solve(const HandleSystem& system, SolveState& state, const Targets& targets,
           std::span<float> transforms);

}  // namespace mimic::deform
