// A character's cache at start: the configured one when fresh, else the state folder's, else a
// bake into the state folder; refused caches named with the reason; no bake when not allowed.
#include "firmware/app/caches.hpp"

#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "firmware/core/error.hpp"
#include "firmware/deform/bake.hpp"
#include "firmware/deform/cache.hpp"
#include "firmware/geometry/mesh_io.hpp"
#include "tests/config/config_test_support.hpp"

namespace mimic::app {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

class Caches : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::scratch_dir();
    character_.name = "blob";
    character_.mesh = dir_ / "blob.off";
    character_.cache = dir_ / "shipped" / "blob.cache";
    geometry::write_off(character_.mesh, test::ellipsoid(2, 3, 1, 1));
  }
  void bake_configured() {
    fs::create_directories(character_.cache.parent_path());
    deform::bake(test::ellipsoid(2, 3, 1, 1), {},
                 deform::source_hash(character_.mesh, deform::bake_params({})), character_.cache);
  }
  fs::path state() const { return dir_ / "state"; }
  // The bake as mimicd runs it: mimic-bake in a process of its own.
  static Baker baker() { return bake_program(MIMIC_BAKE_PROGRAM); }
  fs::path dir_;
  config::Character character_;
};

TEST_F(Caches, TheConfiguredCacheWhenFresh) {
  bake_configured();
  const CacheChoice c = choose_cache(character_, state(), baker());
  EXPECT_EQ(c.source, CacheChoice::Source::configured);
  EXPECT_EQ(c.path, character_.cache);
  EXPECT_EQ(c.refused, "");
  EXPECT_FALSE(fs::exists(state()));
}

TEST_F(Caches, MissingIsBakedIntoTheStateFolderThenReused) {
  std::vector<std::string> progress;
  const CacheChoice baked = choose_cache(character_, state(), baker(),
                                         [&](const std::string& p) { progress.push_back(p); });
  EXPECT_EQ(baked.source, CacheChoice::Source::baked);
  EXPECT_EQ(baked.path, state() / "caches" / "blob.cache");
  EXPECT_THAT(baked.refused, HasSubstr("no such file"));
  ASSERT_FALSE(progress.empty());
  EXPECT_THAT(progress.front(), HasSubstr("blob: "));
  deform::CacheOpenOptions fresh;
  fresh.source_mesh = character_.mesh;
  EXPECT_NO_THROW(deform::CharacterCache::open(baked.path, fresh));
  // The next start finds it there.
  const CacheChoice again = choose_cache(character_, state(), Baker{});
  EXPECT_EQ(again.source, CacheChoice::Source::state);
  EXPECT_EQ(again.path, baked.path);
}

TEST_F(Caches, AStaleCacheIsRefusedWithItsReason) {
  bake_configured();
  geometry::write_off(character_.mesh, test::ellipsoid(2, 3, 1.2, 1));  // the mesh changed
  try {
    choose_cache(character_, state(), Baker{});
    FAIL() << "a stale cache was used";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("blob: no usable cache ("));
    EXPECT_THAT(e.what(), HasSubstr("stale cache"));
  }
  const CacheChoice baked = choose_cache(character_, state(), baker());
  EXPECT_EQ(baked.source, CacheChoice::Source::baked);
}

TEST_F(Caches, ACorruptCacheIsRefused) {
  bake_configured();
  std::string bytes = [&] {
    std::ifstream in(character_.cache, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x55);
  std::ofstream(character_.cache, std::ios::binary) << bytes;
  const CacheChoice c = choose_cache(character_, state(), baker());
  EXPECT_EQ(c.source, CacheChoice::Source::baked);
  EXPECT_THAT(c.refused, HasSubstr(character_.cache.string()));
}

TEST_F(Caches, AnUnbakeableMeshSaysSo) {
  test::write_text(character_.mesh, "OFF\n3 1 0\n0 0 0\n");
  try {
    choose_cache(character_, state(), baker());
    FAIL() << "baked a broken mesh";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("and baking " + (state() / "caches/blob.cache").string() + " failed"));
  }
  EXPECT_FALSE(fs::exists(state() / "caches" / "blob.cache"));
}

TEST_F(Caches, AMissingBakeProgramIsNamed) {
  try {
    choose_cache(character_, state(), bake_program(dir_ / "no-such-bake"));
    FAIL() << "a missing program baked";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no-such-bake"));
    EXPECT_THAT(e.what(), HasSubstr("cannot start the bake program"));
  }
  EXPECT_FALSE(fs::exists(state() / "caches" / "blob.cache"));
}

TEST_F(Caches, ABakeStoppedMidwayLeavesNothing) {
  struct Stop {};
  int phases = 0;
  EXPECT_THROW(choose_cache(character_, state(), baker(),
                            [&](const std::string&) {
                              if (++phases == 2) throw Stop{};
                            }),
               Stop);
  EXPECT_EQ(phases, 2);
  EXPECT_FALSE(fs::exists(state() / "caches" / "blob.cache"));
  for (const auto& entry : fs::directory_iterator(state() / "caches"))
    ADD_FAILURE() << "left behind: " << entry.path();
}

TEST(BakeProgram, BadUsageAndMeshesAreRefusedWithTheirReason) {
  const fs::path dir = test::scratch_dir();
  try {
    bake_program(MIMIC_BAKE_PROGRAM)(dir / "none.off", dir / "out.cache", {});
    FAIL() << "baked a missing mesh";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("the bake failed (exit status 1)"));
    EXPECT_THAT(e.what(), HasSubstr("none.off"));
  }
  EXPECT_FALSE(fs::exists(dir / "out.cache"));
}

}  // namespace
}  // namespace mimic::app
