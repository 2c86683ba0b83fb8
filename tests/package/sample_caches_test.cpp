// The caches the package ships are baked on the build host (x86_64) and must load on the board:
// this runs in every build, and in the cross builds under qemu-user (arm64, armhf), where the
// loader reads the host's bytes. Each opens fresh against its mesh (header, byte order, checksums,
// values), and its skin gives the rest pose back with identity transforms.
#include <cmath>
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>

#include "firmware/deform/blend.hpp"
#include "firmware/deform/cache.hpp"

namespace mimic::deform {
namespace {
namespace fs = std::filesystem;

class SampleCache : public ::testing::TestWithParam<const char*> {};

TEST_P(SampleCache, LoadsAndGivesTheRestPoseBack) {
  const fs::path samples(MIMIC_SAMPLES_DIR);
  const fs::path cache = samples / "caches" / (std::string(GetParam()) + ".cache");
  const fs::path mesh = samples / "meshes" / (std::string(GetParam()) + ".off");
  if (!fs::exists(cache) || !fs::exists(mesh))
    GTEST_SKIP() << "no " << cache << " (the sample_caches target bakes it with a host tool)";
  CacheOpenOptions options;
  options.source_mesh = mesh;
  const CharacterCache c = CharacterCache::open(cache, options);
  EXPECT_GT(c.vertex_count(), 1000);
  EXPECT_GT(c.transform_count(), 0);
  const BlendSkin skin = c.skin();
  std::vector<float> identity(static_cast<std::size_t>(skin.transform_count) * kTransformFloats,
                              0.0f);
  for (int t = 0; t < skin.transform_count; ++t)
    for (int r = 0; r < 3; ++r)
      identity[static_cast<std::size_t>(t * kTransformFloats + r * 4 + r)] = 1.0f;
  std::vector<float> out(skin.rest.size());
  blend_vertices(skin, identity, out);
  double worst = 0;
  for (std::size_t i = 0; i < out.size(); ++i)
    worst = std::max(worst, static_cast<double>(std::abs(out[i] - skin.rest[i])));
  EXPECT_LT(worst, 1e-3) << "the identity does not give the rest pose back";
}

INSTANTIATE_TEST_SUITE_P(Shipped, SampleCache,
                         ::testing::Values("armadillo", "man", "cow", "diplodocus"));

}  // namespace
}  // namespace mimic::deform
