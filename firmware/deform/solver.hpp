#pragma once
// The runtime deformation solvers (paper §3.4). A solver is made from a loaded character cache,
// is given a handle set once (factorizations happen there, in milliseconds), and then each frame
// turns handle targets into the T control transforms of the BlendSkin (X = W R).
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace mimic::deform {

class CharacterCache;  // a loaded, validated, memory-mapped bake (cache.hpp)

// One handle: a set of mesh vertices whose centroid is pulled to a target position.
struct Handle {
  std::vector<int> vertices;
};

// A frame's local/global iterations when SolverOptions leaves them at 0: paper 8 (the paper's "a
// few"), arap 16 (it converges further along a motion with more; both stay under 0.3 ms a frame on
// the bench machine, bench_solver).
int default_iterations(std::string_view solver);

struct SolverOptions {
  int iterations = 0;  // local/global iterations a frame (Eq. 9); 0: default_iterations
  // w in E(R)/E0 + w^2 |Phi W R - C|^2 / d^2 (E0 the rest-normalized energy, d the bbox
  // diagonal): large, so the handles are nearly hard constraints (residual well under 0.5 % of d).
  double handle_weight = 30.0;
};

class Solver {
 public:
  virtual ~Solver() = default;
  // Sets the handles and factorizes U^T U for them (required before the first solve; an empty set
  // is allowed and keeps the rest pose). Also resets the warm start.
  virtual void set_handles(std::span<const Handle> handles) = 0;
  // targets: m by 3 handle-centroid targets in model coordinates (m = handle count).
  // transforms: T by 12 output (BlendSkin layout); also the warm start of the next frame.
  virtual void solve(const Eigen::Matrix<double, Eigen::Dynamic, 3>& targets,
                     std::span<float> transforms) = 0;
  // Back to the rest pose (identity transforms as the warm start).
  virtual void reset() = 0;
};

// The cache section "solver.<solver>.<part>" (part A0, K or G; solver_data.hpp writes them).
std::string solver_section(std::string_view solver, std::string_view part);

// name: "paper" (Eq. 8-9 as written) or "arap" (ARAP energy in the same reduced space).
std::unique_ptr<Solver> make_solver(std::string_view name, const CharacterCache& cache,
                                    const SolverOptions& options = {});

}  // namespace mimic::deform
