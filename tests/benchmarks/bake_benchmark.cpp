// The bake and the cache load (issue 2 targets, Release, this machine's 2 cores for the bake):
//   bake <= 1.0 s for armadillo (26k vertices), <= 2.5 s for armadillo-fine (104k);
//   cache load (map + validate every checksum) <= 20 ms for armadillo-fine.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>

#include "firmware/deform/bake.hpp"
#include "firmware/deform/cache.hpp"
#include "tests/benchmarks/bench_samples.hpp"

namespace {

namespace fs = std::filesystem;

const char* kMeshes[] = {"armadillo", "armadillo-fine"};

fs::path cache_path(const std::string& name) {
  return fs::temp_directory_path() / ("mimic-bench-" + name + ".mimic");
}

void BM_Bake(benchmark::State& state) {
  const std::string name = kMeshes[state.range(0)];
  const mimic::geometry::TriMesh mesh = mimic::bench::sample_mesh(name);
  std::map<std::string, double> phases;
  for (auto _ : state) {
    const mimic::deform::BakeReport r = mimic::deform::bake(mesh, {}, 0, cache_path(name));
    for (const auto& p : r.phases) phases[p.name] += p.seconds;
    state.counters["controls"] = r.transforms;
    state.counters["crossed"] = r.crossed_triangles;
  }
  for (const auto& [phase, s] : phases)
    state.counters[phase + "_s"] = s / static_cast<double>(state.iterations());
  state.counters["vertices"] = mesh.vertex_count();
  state.SetLabel(name);
}
BENCHMARK(BM_Bake)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

void BM_CacheLoad(benchmark::State& state) {
  const std::string name = kMeshes[state.range(0)];
  const fs::path path = cache_path(name);
  if (!fs::exists(path)) mimic::deform::bake(mimic::bench::sample_mesh(name), {}, 0, path);
  for (auto _ : state) {
    const auto cache = mimic::deform::CharacterCache::open(path);
    benchmark::DoNotOptimize(cache.skin().weight.data());
  }
  state.counters["MB"] = static_cast<double>(fs::file_size(path)) / 1e6;
  state.SetLabel(name);
}
BENCHMARK(BM_CacheLoad)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
