// Quality of the reduced solvers against the converged full ARAP solve on the sample characters
// (issue 2 targets, `arap` solver: arap_energy_ratio <= 2.5, handle_residual <= 0.005,
// folded_fraction <= 0.0005 over the scripted poses; `paper`: figures recorded, no bound).
// Label "slow": each mesh is baked and its references converge once (then they are cached in
// <build>/tests/solve/reference). Needs <build>/samples/meshes; skips with a message without.
#include <gtest/gtest.h>

#include <cstdio>

#include "firmware/deform/bake.hpp"
#include "firmware/deform/cache.hpp"
#include "firmware/deform/handles.hpp"
#include "firmware/deform/solver_quality.hpp"
#include "firmware/geometry/mesh_io.hpp"
#include "tests/solve/test_meshes.hpp"

namespace mimic::deform {
namespace {

class SampleQuality : public ::testing::TestWithParam<const char*> {};

ScriptedRun run_on(const std::filesystem::path& cache_path, const char* solver, int handles) {
  const CharacterCache cache = CharacterCache::open(cache_path);
  const geometry::TriMesh mesh = cache_mesh(cache);
  ScriptedRunOptions options;
  options.frames = 60;
  options.reference_dir = std::filesystem::path(MIMIC_BINARY_DIR) / "tests" / "solve" / "reference";
  return run_scripted(cache, mesh, solver, extremity_handles(mesh, handles), options);
}

TEST_P(SampleQuality, ArapSolverMeetsTheTargetsAndPaperIsReported) {
  const std::filesystem::path source = testing::sample_mesh(GetParam());
  if (source.empty()) {
    GTEST_SKIP() << "sample mesh " << GetParam() << ".off not in " << MIMIC_SAMPLES_DIR
                 << "/meshes (fetch the samples first)";
  }
  const std::filesystem::path cache_path = std::filesystem::path(MIMIC_BINARY_DIR) / "tests" /
                                           "solve" / (std::string(GetParam()) + "-quality.mimic");
  std::filesystem::create_directories(cache_path.parent_path());
  const geometry::TriMesh mesh = geometry::read_off(source);
  bake(mesh, ReducedSpaceOptions{}, 0, cache_path);

  for (const char* solver : {"arap", "paper"}) {
    const ScriptedRun run = run_on(cache_path, solver, 6);
    ASSERT_EQ(run.poses.size(), 3u);
    for (const PoseQuality& p : run.poses) {
      std::printf("%s %s %-9s ratio %.3f residual %.5f rms %.5f folded %.6f (reference %d it)\n",
                  GetParam(), solver, p.pose.c_str(), p.arap_energy_ratio, p.handle_residual,
                  p.rms_to_arap, p.folded_fraction, p.reference_iterations);
      EXPECT_TRUE(p.reference_converged) << p.pose;
      EXPECT_GE(p.arap_energy_ratio, 0.99) << p.pose;
    }
    const PoseQuality w = worst_pose(run.poses);
    RecordProperty(std::string(solver) + "_arap_energy_ratio", std::to_string(w.arap_energy_ratio));
    RecordProperty(std::string(solver) + "_handle_residual", std::to_string(w.handle_residual));
    RecordProperty(std::string(solver) + "_folded_fraction", std::to_string(w.folded_fraction));
    if (std::string(solver) == "arap") {
      EXPECT_LE(w.arap_energy_ratio, 2.5);
      EXPECT_LE(w.handle_residual, 0.005);
      EXPECT_LE(w.folded_fraction, 0.0005);
    }
  }
  std::filesystem::remove(cache_path);
}

INSTANTIATE_TEST_SUITE_P(Characters, SampleQuality,
                         ::testing::Values("armadillo", "man", "diplodocus"));

}  // namespace
}  // namespace mimic::deform
