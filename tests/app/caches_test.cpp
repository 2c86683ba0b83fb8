// A character's cache at start: the configured one when fresh, else the state folder's, else a
// bake into the state folder; refused caches named with the reason; no bake when not allowed.
#include "firmware/app/caches.hpp"

#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <type_traits>

#include <xxhash.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "firmware/deform/bake.hpp"
#include "firmware/deform/cache.hpp"
#include "firmware/deform/cache_writer.hpp"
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

std::vector<std::byte> file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  const std::string s((std::istreambuf_iterator<char>(in)), {});
  std::vector<std::byte> b(s.size());
  std::memcpy(b.data(), s.data(), s.size());
  return b;
}

// The header's fields as cache.cpp lays them out, and its checksum made to match again: a cache
// another build wrote, not a damaged one.
constexpr std::size_t kVersionAt = 8, kByteOrderAt = 12, kHeaderChecksumAt = 120;
void put_u32(std::vector<std::byte>& b, std::size_t at, std::uint32_t v) {
  std::memcpy(b.data() + at, &v, sizeof v);
  const std::uint64_t sum = XXH3_64bits(b.data(), kHeaderChecksumAt);
  std::memcpy(b.data() + kHeaderChecksumAt, &sum, sizeof sum);
}

// The cache rewritten through the writer with its last mesh coordinate NaN: every checksum
// matches, the values do not.
std::vector<std::byte> with_a_nan(const fs::path& p) {
  const deform::CharacterCache good = deform::CharacterCache::open(p);
  deform::CacheWriter w;
  for (const deform::SectionView& s : good.sections()) {
    auto copy = [&](auto zero) {
      std::vector<decltype(zero)> d(s.bytes / sizeof zero);
      std::memcpy(d.data(), s.data, s.bytes);
      if constexpr (std::is_floating_point_v<decltype(zero)>)
        if (s.name == "mesh.V" && !d.empty())
          d.back() = std::numeric_limits<decltype(zero)>::quiet_NaN();
      w.add(std::string(s.name), std::span<const decltype(zero)>(d), s.rows, s.cols);
    };
    switch (s.type) {
      case deform::ElementType::f32:
        copy(0.0f);
        break;
      case deform::ElementType::f64:
        copy(0.0);
        break;
      case deform::ElementType::i32:
        copy(std::int32_t{0});
        break;
      case deform::ElementType::u16:
        copy(std::uint16_t{0});
        break;
      case deform::ElementType::u8:
        copy(std::uint8_t{0});
        break;
    }
  }
  return w.serialize(good.info());
}

// A cache from another architecture's build (the other byte order), another format version, or
// with valid checksums but a NaN in it: refused at start with the reason, in the configured place
// and in the state folder alike, and baked again; never used, never a crash.
TEST_F(Caches, ForeignAndPoisonedCachesAreRefusedAndBakedAgain) {
  struct Case {
    const char* name;
    std::function<std::vector<std::byte>(const fs::path&)> spoil;
    const char* reason;
  };
  const std::vector<Case> cases = {
      {"byte order",
       [](const fs::path& p) {
         auto b = file_bytes(p);
         put_u32(b, kByteOrderAt, 0x04030201u);
         return b;
       },
       "another byte order"},
      {"version",
       [](const fs::path& p) {
         auto b = file_bytes(p);
         put_u32(b, kVersionAt, deform::kCacheFormatVersion + 1);
         return b;
       },
       "bake it again"},
      {"nan", with_a_nan, "section 'mesh.V': element"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    fs::remove_all(state());
    bake_configured();
    const std::vector<std::byte> spoiled = c.spoil(character_.cache);
    write_file_atomic(character_.cache, std::span<const std::byte>(spoiled));
    const CacheChoice baked = choose_cache(character_, state(), baker());
    EXPECT_EQ(baked.source, CacheChoice::Source::baked);
    EXPECT_THAT(baked.refused, HasSubstr(character_.cache.string()));
    EXPECT_THAT(baked.refused, HasSubstr(c.reason));
    // The same in the state folder (a bake by an older build kept there): baked over.
    write_file_atomic(baked.path, std::span<const std::byte>(spoiled));
    const CacheChoice again = choose_cache(character_, state(), baker());
    EXPECT_EQ(again.source, CacheChoice::Source::baked);
    EXPECT_THAT(again.refused, HasSubstr(baked.path.string() + ": "));
    EXPECT_THAT(again.refused, HasSubstr(c.reason));
    deform::CacheOpenOptions fresh;
    fresh.source_mesh = character_.mesh;
    EXPECT_NO_THROW(deform::CharacterCache::open(again.path, fresh));
  }
}

// A bake killed with the daemon (a power cut; systemd's SIGKILL of the unit's processes) leaves
// atomic_file's temporary beside the cache: the next bake of that cache removes it.
TEST_F(Caches, ATemporaryAKilledBakeLeftIsRemoved) {
  fs::create_directories(state() / "caches");
  const fs::path left = state() / "caches" / ".blob.cache.tmp-Ab12Cd";
  test::write_text(left, "half a cache");
  test::write_text(state() / "caches" / ".other.cache.tmp-Ab12Cd", "another's");
  const CacheChoice baked = choose_cache(character_, state(), baker());
  EXPECT_EQ(baked.source, CacheChoice::Source::baked);
  EXPECT_FALSE(fs::exists(left)) << "a killed bake's temporary stays";
  EXPECT_TRUE(fs::exists(state() / "caches" / ".other.cache.tmp-Ab12Cd"))
      << "only this cache's temporaries go";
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
