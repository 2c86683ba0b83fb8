#include "firmware/deform/solver_quality.hpp"

#include <algorithm>
#include <chrono>

#include "firmware/core/error.hpp"
#include "firmware/deform/arap_reference.hpp"
#include "firmware/deform/blend.hpp"
#include "firmware/deform/quality.hpp"

namespace mimic::deform {

using geometry::TriMesh;
using Clock = std::chrono::steady_clock;

namespace {

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

ScriptedRun run_scripted(const CharacterCache& cache, const TriMesh& mesh, SolverKind solver,
                         std::span<const Handle> handles, const ScriptedRunOptions& options) {
  if (options.quality && options.reference_dir.empty())
    throw error_at("run_scripted", "no reference directory");
  const std::vector<Handle> handle_list(handles.begin(), handles.end());
  const std::vector<ScriptedPose> poses = scripted_poses(mesh, handle_list);
  const Targets rest_targets = handle_centroids(mesh.V, handles);
  const ArapSpokes spokes = arap_spokes(mesh);

  ScriptedRun run;
  const SolverSections sections = solver_sections(cache, solver, options.solver);
  auto start = Clock::now();
  const HandleSystem system = precompute_handles(sections, handles);
  run.precompute_handles_ms = ms_since(start);
  SolveState state = make_solve_state(system);

  const BlendSkin skin = cache.skin();
  std::vector<float> transforms(static_cast<std::size_t>(skin.transform_count) * kTransformFloats);
  std::vector<float> X(static_cast<std::size_t>(skin.vertex_count) * 3);
  for (int f = 0; f < options.frames; ++f) {
    int pose = -1;
    const Targets targets = scripted_targets(rest_targets, poses, f, options.frames, &pose);
    start = Clock::now();
    solve(system, state, targets, transforms);
    run.solve_ms.push_back(ms_since(start));
    start = Clock::now();
    blend_vertices(skin, transforms, X);
    run.reconstruct_ms.push_back(ms_since(start));
    if (pose < 0 || !options.quality) continue;

    const ScriptedPose& key = poses[static_cast<std::size_t>(pose)];
    const geometry::Vertices ours =
        Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>>(
            X.data(), skin.vertex_count, 3)
            .cast<double>();
    const ArapReferenceResult ref =
        cached_arap_reference(options.reference_dir, mesh, handles, key.targets);
    PoseQuality q;
    q.pose = key.name;
    q.energy = arap_energy(mesh, spokes, ours);
    q.reference_energy = ref.energy;
    q.arap_energy_ratio = q.energy / std::max(ref.energy, 1e-300);
    q.handle_residual = handle_residual(mesh, ours, handles, key.targets);
    q.rms_to_arap = rms_to(mesh, ours, ref.X);
    q.folded_fraction = folded_fraction(mesh, spokes, ours);
    q.reference_iterations = ref.iterations;
    q.reference_converged = ref.converged;
    run.poses.push_back(q);
  }
  return run;
}

PoseQuality worst_pose(const std::vector<PoseQuality>& poses) {
  PoseQuality w;
  w.pose = "worst";
  for (const PoseQuality& p : poses) {
    w.arap_energy_ratio = std::max(w.arap_energy_ratio, p.arap_energy_ratio);
    w.handle_residual = std::max(w.handle_residual, p.handle_residual);
    w.rms_to_arap = std::max(w.rms_to_arap, p.rms_to_arap);
    w.folded_fraction = std::max(w.folded_fraction, p.folded_fraction);
  }
  return w;
}

}  // namespace mimic::deform
