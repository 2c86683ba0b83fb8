// `mimic check` on the shipped configs/ (4 characters, 8 presets, the appliance), with the caches
// baked here by `mimic bake` from the build tree's samples (target `samples`): a few seconds of
// bakes, so labelled slow.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "tests/config/config_test_support.hpp"
#include "tests/support/test_data.hpp"

namespace mimic::test {
namespace {

namespace fs = std::filesystem;

// The shipped configs/, with caches baked here from the build tree's samples.
TEST(CheckShippedConfigs, AllWellOnceBaked) {
  const fs::path samples(MIMIC_SAMPLES_DIR);
  if (!fs::exists(samples / "meshes" / "cow.off"))
    MIMIC_WITHOUT_TEST_DATA() << "no sample meshes in " << samples
                              << " (build the `samples` target)";
  const fs::path caches = scratch_dir();
  const std::string env = "MIMIC_SAMPLES=" + quoted(samples) + " MIMIC_CACHE=" + quoted(caches);
  const fs::path configs = fs::path(MIMIC_SOURCE_DIR) / "configs";
  for (const char* name : {"cow", "man", "armadillo", "diplodocus"}) {
    SCOPED_TRACE(name);
    const fs::path character = configs / "characters" / (std::string(name) + ".toml");
    auto r = run_mimic("check " + quoted(character), env);
    EXPECT_EQ(r.status, 65) << "no cache yet: " << r.output;  // EX_DATAERR
    EXPECT_NE(r.output.find("does not exist (expected a baked cache"), std::string::npos);
    r = run_mimic(fmt::format("bake {} -o {}",
                              quoted(samples / "meshes" / (std::string(name) + ".off")),
                              quoted(caches / (std::string(name) + ".cache"))));
    ASSERT_EQ(r.status, 0) << "the bake refuses a shipped mesh: " << r.output;
    r = run_mimic("check " + quoted(character), env);
    EXPECT_EQ(r.status, 0) << r.output;
  }
  const auto r = run_mimic("check " + quoted(configs / "mimic.toml"), env);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("OK (4 characters, 8 presets)"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace mimic::test
