// The reduced solvers (issue 2 targets, Release, one core for a frame):
//   solve (all iterations of a frame, without X = W R) <= 0.3 ms for each solver, within 20 % of
//   each other from 26k to 104k vertices and from 4 to 12 handles;
// and the bake-time precomputation of their matrices (solver_data.hpp), which runs on two threads.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "firmware/deform/bake.hpp"
#include "firmware/deform/cache.hpp"
#include "firmware/deform/geodesic.hpp"
#include "firmware/deform/handles.hpp"
#include "firmware/deform/quality.hpp"
#include "firmware/deform/solver.hpp"
#include "firmware/deform/solver_data.hpp"
#include "firmware/deform/solver_quality.hpp"
#include "tests/benchmarks/bench_samples.hpp"

namespace {

namespace fs = std::filesystem;
using namespace mimic;

const char* kMeshes[] = {"armadillo", "armadillo-fine"};
const deform::SolverKind kSolvers[] = {deform::SolverKind::paper, deform::SolverKind::arap};

struct Baked {
  geometry::TriMesh mesh;
  deform::ReducedSpace space;
};

// One reduced space per mesh for the precomputation benchmarks.
const Baked& baked(int mesh) {
  static std::map<int, std::unique_ptr<Baked>> cache;
  auto& b = cache[mesh];
  if (!b) {
    b = std::make_unique<Baked>();
    b->mesh = bench::sample_mesh(kMeshes[mesh]);
    b->space = deform::build_reduced_space(b->mesh, {});
  }
  return *b;
}

// One baked cache file per mesh for the runtime benchmarks.
const deform::CharacterCache& loaded(int mesh) {
  static std::map<int, std::unique_ptr<deform::CharacterCache>> cache;
  auto& c = cache[mesh];
  if (!c) {
    const fs::path path =
        fs::temp_directory_path() / ("mimic-bench-solver-" + std::string(kMeshes[mesh]) + ".mimic");
    deform::bake(bench::sample_mesh(kMeshes[mesh]), {}, 0, path);
    c = std::make_unique<deform::CharacterCache>(deform::CharacterCache::open(path));
  }
  return *c;
}

void BM_PaperSolverData(benchmark::State& state) {
  const Baked& b = baked(static_cast<int>(state.range(0)));
  for (auto _ : state)
    benchmark::DoNotOptimize(deform::paper_solver_data(b.mesh, b.space).A0.data());
  state.SetLabel(kMeshes[state.range(0)]);
}
BENCHMARK(BM_PaperSolverData)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

void BM_ArapSolverData(benchmark::State& state) {
  const Baked& b = baked(static_cast<int>(state.range(0)));
  for (auto _ : state)
    benchmark::DoNotOptimize(deform::arap_solver_data(b.mesh, b.space).A0.data());
  state.SetLabel(kMeshes[state.range(0)]);
}
BENCHMARK(BM_ArapSolverData)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// The arap solver's rotation clusters alone (48 farthest-point samples, geodesic Voronoi).
void BM_RotationClusters(benchmark::State& state) {
  const Baked& b = baked(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        deform::geodesic_voronoi(b.mesh, deform::farthest_point_samples(b.mesh, 48)).data());
  }
  state.SetLabel(kMeshes[state.range(0)]);
}
BENCHMARK(BM_RotationClusters)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// One frame: all iterations of the solve towards targets on the scripted path (no X = W R).
// Args: solver, mesh, handles.
void BM_Solve(benchmark::State& state) {
  const deform::SolverKind solver = kSolvers[state.range(0)];
  const deform::CharacterCache& cache = loaded(static_cast<int>(state.range(1)));
  const geometry::TriMesh mesh = deform::cache_mesh(cache);
  const auto handles = deform::extremity_handles(mesh, static_cast<int>(state.range(2)));
  const auto poses = deform::scripted_poses(mesh, handles);
  const deform::Targets rest = deform::handle_centroids(mesh.V, handles);
  const deform::HandleSystem system =
      deform::precompute_handles(deform::solver_sections(cache, solver), handles);
  deform::SolveState s = deform::make_solve_state(system);
  std::vector<float> T(static_cast<std::size_t>(cache.transform_count()) *
                       deform::kTransformFloats);
  constexpr int kFrames = 64;
  std::vector<deform::Targets> path;
  for (int f = 0; f < kFrames; ++f)
    path.push_back(deform::scripted_targets(rest, poses, f, kFrames));
  int f = 0;
  for (auto _ : state) {
    deform::solve(system, s, path[static_cast<std::size_t>(f)], T);
    f = (f + 1) % kFrames;
    benchmark::DoNotOptimize(T.data());
  }
  state.counters["vertices"] = cache.vertex_count();
  state.SetLabel(std::string(deform::solver_name(solver)) + " " + kMeshes[state.range(1)]);
}
BENCHMARK(BM_Solve)->ArgsProduct({{0, 1}, {0, 1}, {4, 12}})->Unit(benchmark::kMicrosecond);

// A handle set change: precompute_handles (factorization of the reduced system). Args: solver,
// mesh.
void BM_SetHandles(benchmark::State& state) {
  const deform::CharacterCache& cache = loaded(static_cast<int>(state.range(1)));
  const geometry::TriMesh mesh = deform::cache_mesh(cache);
  const auto handles = deform::extremity_handles(mesh, 6);
  const deform::SolverSections sections = deform::solver_sections(cache, kSolvers[state.range(0)]);
  for (auto _ : state)
    benchmark::DoNotOptimize(deform::precompute_handles(sections, handles).P.data());
  state.SetLabel(std::string(deform::solver_name(kSolvers[state.range(0)])) + " " +
                 kMeshes[state.range(1)]);
}
BENCHMARK(BM_SetHandles)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace
