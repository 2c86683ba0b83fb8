#pragma once
// Runs a solver along the scripted handle path (handles.hpp) and measures it: per-frame solve and
// reconstruction times, and at each key pose the quality figures of quality.hpp against the
// converged full ARAP reference (arap_reference.hpp). Shared by `mimic bench deform` and the tests.
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "firmware/deform/cache.hpp"
#include "firmware/deform/handles.hpp"
#include "firmware/deform/solver.hpp"
#include "firmware/geometry/mesh.hpp"

namespace mimic::deform {

struct PoseQuality {
  std::string pose;
  double arap_energy_ratio = 0.0;  // ours / converged full ARAP (both against the rest pose)
  double handle_residual = 0.0;    // max centroid distance / bbox diagonal
  double rms_to_arap = 0.0;        // RMS vertex distance to the reference / bbox diagonal
  double folded_fraction = 0.0;    // local fold-overs (quality.hpp)
  double energy = 0.0, reference_energy = 0.0;
  int reference_iterations = 0;
  bool reference_converged = false;
};

struct ScriptedRunOptions {
  int frames = 120;                     // along rest -> kung_fu -> lean -> head_down -> rest
  std::filesystem::path reference_dir;  // where converged references are cached (required
                                        // when quality is on)
  bool quality = true;                  // false: times only, no key-pose figures (poses empty)
  SolverOptions solver;
};

struct ScriptedRun {
  double precompute_handles_ms = 0.0;
  std::vector<double> solve_ms;        // per frame, all iterations, without X = W R
  std::vector<double> reconstruct_ms;  // per frame, X = W R on the CPU
  std::vector<PoseQuality> poses;      // one per key pose
};

ScriptedRun run_scripted(const CharacterCache& cache, const geometry::TriMesh& mesh,
                         SolverKind solver, std::span<const Handle> handles,
                         const ScriptedRunOptions& options);

// The worst (largest) value of each figure over the poses (pose = "worst").
PoseQuality worst_pose(const std::vector<PoseQuality>& poses);

}  // namespace mimic::deform
