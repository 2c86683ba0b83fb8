// Quality of the reduced solvers against the converged full ARAP solve on the sample characters
// (issue 2, `arap` solver: arap_energy_ratio <= 2.5 on man and diplodocus, <= 7.0 on the armadillo,
// the known limit of the reduced space there (below), handle_residual <= 0.005, folded_fraction
// <= 0.0005 over the scripted poses; `paper`: figures recorded, and the arap solver must beat it).
// Label "slow": each mesh is baked and its references converge once (then they are cached in
// <build>/tests/solve/reference). Needs <build>/samples/meshes; skips with a message without.
#include <gtest/gtest.h>

#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "firmware/deform/bake.hpp"
#include "firmware/deform/cache.hpp"
#include "firmware/deform/handles.hpp"
#include "firmware/deform/solver_quality.hpp"
#include "firmware/geometry/mesh_io.hpp"
#include "tests/solve/test_meshes.hpp"
#include "tests/support/test_data.hpp"

namespace mimic::deform {
namespace {

// The bound on the arap solver's worst-pose energy ratio. The target is 2.5 (issue 2), met on man
// and diplodocus. On the armadillo the bound is 7.0, decided after issue 2's measurements: its
// head_down pose (the topmost handle drags the raised right hand down and forward) needs a bend
// of the torso that the reduced isoline family (8 fields x 10 isolines, rotations on 48 geodesic
// clusters) cannot make, and no reduced space measured there reached 2.5 within a frame's budget.
// A known limit of the method as built, not a target met: the test's name and messages say so.
struct Sample {
  const char* name;
  double arap_ratio_bound;
  const char* bound;  // what the bound is: the target, or the known limit
};

// gtest prints a parameter in the test's listing; without this it dumps the struct's bytes.
void PrintTo(const Sample& sample, std::ostream* os) {
  *os << sample.name;
}

class SampleQuality : public ::testing::TestWithParam<Sample> {};

ScriptedRun run_on(const std::filesystem::path& cache_path, SolverKind solver, int handles) {
  const CharacterCache cache = CharacterCache::open(cache_path);
  const geometry::TriMesh mesh = cache_mesh(cache);
  ScriptedRunOptions options;
  options.frames = 120;  // as `mimic bench deform`
  options.reference_dir = std::filesystem::path(MIMIC_BINARY_DIR) / "tests" / "solve" / "reference";
  return run_scripted(cache, mesh, solver, extremity_handles(mesh, handles), options);
}

TEST_P(SampleQuality, ArapSolverWithinItsBoundAndBetterThanPaper) {
  const Sample sample = GetParam();
  const std::filesystem::path source = testing::sample_mesh(sample.name);
  if (source.empty()) {
    MIMIC_WITHOUT_TEST_DATA() << "sample mesh " << sample.name << ".off not in "
                              << MIMIC_SAMPLES_DIR << "/meshes (fetch the samples first)";
  }
  const std::filesystem::path cache_path = std::filesystem::path(MIMIC_BINARY_DIR) / "tests" /
                                           "solve" / (std::string(sample.name) + "-quality.mimic");
  std::filesystem::create_directories(cache_path.parent_path());
  const geometry::TriMesh mesh = geometry::read_off(source);
  bake(mesh, ReducedSpaceOptions{}, 0, cache_path);

  std::vector<PoseQuality> arap;
  for (const SolverKind kind : {SolverKind::arap, SolverKind::paper}) {
    const std::string solver(solver_name(kind));
    const ScriptedRun run = run_on(cache_path, kind, 6);
    ASSERT_EQ(run.poses.size(), 3u);
    for (const PoseQuality& p : run.poses) {
      // The reference stops at 1e-6 relative change or 1000 iterations (the definition).
      std::printf("%s %s %-9s ratio %.3f residual %.5f rms %.5f folded %.6f (reference %d it%s)\n",
                  sample.name, solver.c_str(), p.pose.c_str(), p.arap_energy_ratio,
                  p.handle_residual, p.rms_to_arap, p.folded_fraction, p.reference_iterations,
                  p.reference_converged ? "" : ", at the cap");
      EXPECT_GE(p.arap_energy_ratio, 0.99) << p.pose;  // nothing beats the full optimum
    }
    const PoseQuality w = worst_pose(run.poses);
    RecordProperty(solver + "_arap_energy_ratio", std::to_string(w.arap_energy_ratio));
    RecordProperty(solver + "_handle_residual", std::to_string(w.handle_residual));
    RecordProperty(solver + "_folded_fraction", std::to_string(w.folded_fraction));
    if (kind == SolverKind::arap) {
      arap = run.poses;
      EXPECT_LE(w.arap_energy_ratio, sample.arap_ratio_bound)
          << sample.name << "'s worst pose against its bound, " << sample.bound;
      EXPECT_LE(w.handle_residual, 0.005);
      EXPECT_LE(w.folded_fraction, 0.0005);
    } else {
      // The reason for the arap solver: closer to ARAP than the paper's on every pose.
      for (std::size_t k = 0; k < arap.size(); ++k) {
        EXPECT_LT(arap[k].arap_energy_ratio, run.poses[k].arap_energy_ratio) << arap[k].pose;
      }
    }
  }
  std::filesystem::remove(cache_path);
}

INSTANTIATE_TEST_SUITE_P(Characters, SampleQuality,
                         ::testing::Values(Sample{"armadillo", 7.0,
                                                  "the known limit of the reduced isoline space "
                                                  "at head_down (7.0; the target 2.5 is out of "
                                                  "its reach)"},
                                           Sample{"man", 2.5, "the target (2.5)"},
                                           Sample{"diplodocus", 2.5, "the target (2.5)"}),
                         [](const auto& param_info) {
                           return std::string(param_info.param.name) +
                                  (param_info.param.arap_ratio_bound > 2.5 ? "_KnownLimit"
                                                                           : "_Target");
                         });

}  // namespace
}  // namespace mimic::deform
