#include "firmware/deform/cache.hpp"
#include "firmware/deform/cache_writer.hpp"

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <xxhash.h>

#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include <fmt/format.h>

#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/index.hpp"
#include "firmware/deform/reduced_space.hpp"
#include "firmware/geometry/laplacian.hpp"
#include "firmware/geometry/mesh_io.hpp"
#include "tests/geometry/test_meshes.hpp"

using namespace mimic::deform;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

// Header layout offsets (cache.cpp's FileHeader), for corrupting on purpose.
constexpr std::size_t kVersionAt = 8, kByteOrderAt = 12, kSectionCountAt = 48,
                      kTableChecksumAt = 64;
constexpr std::size_t kHeaderChecksumAt = 120, kTableAt = 128, kEntryBytes = 88, kRowsAt = 48;

struct Fixture {
  mimic::geometry::TriMesh mesh = mimic::test::standing_torus(48, 12);
  ReducedSpace space;
  // One directory per process: ctest -j runs these tests as parallel processes.
  fs::path dir = make_dir();
  fs::path mesh_file = dir / "torus.off";
  static fs::path make_dir() {
    const fs::path d =
        fs::path(::testing::TempDir()) / ("mimic-cache-test-" + std::to_string(getpid()));
    fs::create_directories(d);
    return d;
  }
  ~Fixture() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  CacheInfo info;
  std::vector<std::byte> bytes;
  Fixture() {
    const auto M = mimic::geometry::mass_matrix(mesh);
    space = reduced_space_from_fields(
        mesh, M, eigenfields(mimic::geometry::cotangent_matrix(mesh), M, 8), {});
    mimic::geometry::write_off(mesh_file, mesh);
    info.params = {8, 10, 0, 0};
    info.source_hash = source_hash(mesh_file, info.params);
    CacheWriter w = standard_sections(mesh, space);
    const std::vector<double> extra = {1.5, 2.5, 3.5, 4.5, 5.5, 6.5};
    w.add("solver.test", std::span<const double>(extra), 2, 3);
    bytes = w.serialize(info);
  }
  fs::path write(const std::string& name, const std::vector<std::byte>& b) const {
    const fs::path p = dir / name;
    mimic::write_file_atomic(p, std::span<const std::byte>(b));
    return p;
  }
  std::string open_error(const std::vector<std::byte>& b, const CacheOpenOptions& o = {}) const {
    const fs::path p = write("bad.mimic", b);
    try {
      CharacterCache::open(p, o);
    } catch (const mimic::Error& e) {
      return e.what();
    }
    return "(opened)";
  }
};

template <typename T>
void put(std::vector<std::byte>& b, std::size_t at, T value) {
  std::memcpy(b.data() + at, &value, sizeof value);
}
template <typename T>
T get(const std::vector<std::byte>& b, std::size_t at) {
  T v;
  std::memcpy(&v, b.data() + at, sizeof v);
  return v;
}
void reseal_header(std::vector<std::byte>& b) {
  put(b, kHeaderChecksumAt, XXH3_64bits(b.data(), kHeaderChecksumAt));
}
void reseal_table(std::vector<std::byte>& b) {
  const auto n = get<std::uint32_t>(b, kSectionCountAt);
  put(b, kTableChecksumAt, XXH3_64bits(b.data() + kTableAt, n * kEntryBytes));
  reseal_header(b);
}

}  // namespace

TEST(Cache, RoundTripMapsEveryArrayUnchanged) {
  const Fixture f;
  const fs::path p = f.write("torus.mimic", f.bytes);
  CacheOpenOptions o;
  o.source_mesh = f.mesh_file;
  const CharacterCache c = CharacterCache::open(p, o);
  EXPECT_EQ(c.vertex_count(), f.mesh.vertex_count());
  EXPECT_EQ(c.face_count(), f.mesh.face_count());
  EXPECT_EQ(c.field_count(), 8);
  EXPECT_EQ(c.isoline_count(), 10);
  EXPECT_EQ(c.transform_count(), f.space.transform_count());
  EXPECT_EQ(c.crossed_count(), f.space.crossed_count());
  EXPECT_EQ(c.info().source_hash, f.info.source_hash);
  EXPECT_EQ(c.info().params.fields, 8);
  const BlendSkin s = c.skin();
  EXPECT_EQ(s.slots, 16);
  for (std::size_t i = 0; i < mimic::to_size(s.vertex_count * s.slots); ++i) {
    ASSERT_EQ(s.index[i], f.space.skin_index.data()[i]);
    ASSERT_EQ(s.weight[i], f.space.skin_weight.data()[i]);
  }
  for (int v = 0; v < c.vertex_count(); ++v)
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(c.rest()[mimic::to_size(3 * v + k)], static_cast<float>(f.mesh.V(v, k)));
  // Sections are 64-byte aligned in the mapping: usable in place.
  for (const SectionView& v : c.sections())
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data) % 64, 0u) << v.name;
  const auto extra = c.section_f64("solver.test", 2, 3);
  EXPECT_EQ(extra[5], 6.5);
  EXPECT_THAT([&] { c.section_f32("solver.test"); }, ::testing::Throws<mimic::Error>());
  try {
    c.section_f64("solver.test", 3, 2);
    FAIL();
  } catch (const mimic::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("section 'solver.test' is 2 by 3, expected 3 by 2"));
  }
  try {
    c.section_i32("solver.missing");
    FAIL();
  } catch (const mimic::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("torus.mimic: the cache has no section 'solver.missing'"));
  }
}

TEST(Cache, RefusesTruncatedFilesAtEveryLength) {
  const Fixture f;
  for (std::size_t n : {std::size_t{0}, std::size_t{5}, std::size_t{127}, std::size_t{128},
                        std::size_t{300}, f.bytes.size() / 2, f.bytes.size() - 1}) {
    std::vector<std::byte> b(f.bytes.begin(), f.bytes.begin() + static_cast<std::ptrdiff_t>(n));
    EXPECT_THAT(f.open_error(b), HasSubstr("truncated")) << n;
  }
}

TEST(Cache, RefusesAFlippedByteInEverySection) {
  const Fixture f;
  const fs::path p = f.write("good.mimic", f.bytes);
  const CharacterCache good = CharacterCache::open(p);
  std::vector<std::pair<std::string, std::size_t>> where;
  for (const SectionView& v : good.sections())
    if (v.bytes)
      where.emplace_back(std::string(v.name),
                         static_cast<std::size_t>(v.data - good.sections()[0].data));
  const std::size_t first = get<std::uint64_t>(f.bytes, kTableAt + 64);  // offset of section 0
  ASSERT_EQ(where.size(), 13u);
  for (const auto& [name, rel] : where) {
    std::vector<std::byte> b = f.bytes;
    b[first + rel + 3] ^= std::byte{0x10};
    EXPECT_THAT(f.open_error(b),
                HasSubstr("corrupted cache: the checksum of section '" + name + "'"));
  }
  // The header and the table are checked too.
  std::vector<std::byte> b = f.bytes;
  b[30] ^= std::byte{1};
  EXPECT_THAT(f.open_error(b), HasSubstr("header checksum"));
  b = f.bytes;
  b[kTableAt + 50] ^= std::byte{1};
  EXPECT_THAT(f.open_error(b), HasSubstr("section table checksum"));
}

TEST(Cache, RefusesForeignMagicVersionAndByteOrder) {
  const Fixture f;
  std::vector<std::byte> b = f.bytes;
  b[0] = std::byte{'X'};
  EXPECT_THAT(f.open_error(b), HasSubstr("bad.mimic: not a mimic character cache (bad magic"));
  b = f.bytes;
  put<std::uint32_t>(b, kVersionAt, kCacheFormatVersion + 1);
  reseal_header(b);
  EXPECT_THAT(f.open_error(b), HasSubstr("cache format version 2, this build reads version 1"));
  b = f.bytes;
  put<std::uint32_t>(b, kByteOrderAt, 0x04030201u);
  reseal_header(b);
  EXPECT_THAT(f.open_error(b), HasSubstr("another byte order"));
  EXPECT_THAT(f.open_error(std::vector<std::byte>(4096, std::byte{0})), HasSubstr("bad magic"));
}

TEST(Cache, RefusesOversizedCountsBeforeAllocating) {
  const Fixture f;
  std::vector<std::byte> b = f.bytes;
  put<std::uint32_t>(b, kSectionCountAt, 0x7fffffffu);
  reseal_header(b);
  EXPECT_THAT(f.open_error(b), HasSubstr("sections do not fit"));
  // A section claiming 2^40 rows: refused from the table alone.
  b = f.bytes;
  put<std::int64_t>(b, kTableAt + kRowsAt, std::int64_t{1} << 40);
  reseal_table(b);
  EXPECT_THAT(f.open_error(b),
              HasSubstr("corrupted cache: section 'mesh.V' claims 1099511627776 by 3"));
  // Rows and bytes both inflated consistently: then the section runs past the end of the file.
  b = f.bytes;
  const auto rows = static_cast<std::int64_t>(b.size() / 6);
  put<std::int64_t>(b, kTableAt + kRowsAt, rows);
  put<std::uint64_t>(b, kTableAt + 72, static_cast<std::uint64_t>(rows * 12));
  reseal_table(b);
  EXPECT_THAT(f.open_error(b), HasSubstr("outside the"));
}

TEST(Cache, RefusesAStaleCache) {
  const Fixture f;
  const fs::path p = f.write("torus.mimic", f.bytes);
  mimic::geometry::TriMesh moved = f.mesh;
  moved.V(0, 0) += 1e-3;
  const fs::path changed = f.dir / "torus-changed.off";
  mimic::geometry::write_off(changed, moved);
  CacheOpenOptions o;
  o.source_mesh = changed;
  try {
    CharacterCache::open(p, o);
    FAIL() << "a stale cache opened";
  } catch (const mimic::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("torus.mimic: stale cache: "));
    EXPECT_THAT(e.what(), HasSubstr("torus-changed.off or the bake parameters changed"));
  }
  // Other bake parameters make another hash too.
  BakeParams other = f.info.params;
  other.isolines = 12;
  EXPECT_NE(source_hash(f.mesh_file, other), f.info.source_hash);
}

TEST(Cache, RefusesMissingStandardSectionsAndBadIndices) {
  const Fixture f;
  CacheWriter w;
  const std::vector<float> V(9, 0.0f);
  w.add("mesh.V", std::span<const float>(V), 3, 3);
  EXPECT_THAT(f.open_error(w.serialize(f.info)), HasSubstr("no section 'mesh.F'"));
  // A skin index beyond the controls.
  ReducedSpace broken = f.space;
  broken.skin_index(3, 2) = static_cast<std::uint16_t>(broken.transform_count());
  EXPECT_THAT(f.open_error(standard_sections(f.mesh, broken).serialize(f.info)),
              HasSubstr("section 'skin.index': control"));
}

// Checksums valid (the writer computes them), values not: the loader refuses what it would use.
TEST(Cache, RefusesValuesThatAreNotUsableThoughTheChecksumsMatch) {
  const Fixture f;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  struct Case {
    const char* what;
    std::function<void(mimic::geometry::TriMesh&, ReducedSpace&)> spoil;
  };
  const std::vector<Case> cases = {
      {"section 'mesh.V': element 4 is nan",
       [&](auto& m, auto&) { m.V(1, 1) = static_cast<double>(nan); }},
      {"section 'mesh.V': element 6 is inf",
       [&](auto& m, auto&) { m.V(2, 0) = static_cast<double>(inf); }},
      {"section 'mesh.V': coordinate 2 of vertex 0 is", [&](auto& m, auto&) { m.V(0, 2) = 1e20; }},
      {"section 'skin.weight': element", [&](auto&, auto& s) { s.skin_weight(5, 0) = nan; }},
      {"section 'skin.weight': weight 1 of vertex 7 is -0.5",
       [&](auto&, auto& s) { s.skin_weight(7, 1) = -0.5f; }},
      {"section 'skin.weight': the weights of vertex 9 sum to",
       [&](auto&, auto& s) { s.skin_weight(9, 0) += 0.25f; }},
  };
  for (const Case& c : cases) {
    mimic::geometry::TriMesh mesh = f.mesh;
    ReducedSpace space = f.space;
    c.spoil(mesh, space);
    EXPECT_THAT(f.open_error(standard_sections(mesh, space).serialize(f.info)), HasSubstr(c.what));
  }
  // The fields and their values too.
  for (const char* name : {"fields.E", "fields.lambda", "fields.weights", "fields.iso"}) {
    const std::vector<std::byte> bytes = standard_sections(f.mesh, f.space).serialize(f.info);
    const CharacterCache good = CharacterCache::open(f.write("good.mimic", bytes));
    // Rebuild the section with a NaN through the writer so that its checksum matches.
    CacheWriter spoiled;
    for (const SectionView& s : good.sections()) {
      if (s.type == ElementType::f64) {
        std::vector<double> d(s.bytes / 8);
        std::memcpy(d.data(), s.data, s.bytes);
        if (s.name == name && !d.empty()) d.back() = std::numeric_limits<double>::quiet_NaN();
        spoiled.add(std::string(s.name), std::span<const double>(d), s.rows, s.cols);
      } else if (s.type == ElementType::f32) {
        std::vector<float> d(s.bytes / 4);
        std::memcpy(d.data(), s.data, s.bytes);
        if (s.name == name && !d.empty()) d.back() = nan;
        spoiled.add(std::string(s.name), std::span<const float>(d), s.rows, s.cols);
      } else if (s.type == ElementType::i32) {
        std::vector<std::int32_t> d(s.bytes / 4);
        std::memcpy(d.data(), s.data, s.bytes);
        spoiled.add(std::string(s.name), std::span<const std::int32_t>(d), s.rows, s.cols);
      } else if (s.type == ElementType::u16) {
        std::vector<std::uint16_t> d(s.bytes / 2);
        std::memcpy(d.data(), s.data, s.bytes);
        spoiled.add(std::string(s.name), std::span<const std::uint16_t>(d), s.rows, s.cols);
      } else {
        std::vector<std::uint8_t> d(s.bytes);
        std::memcpy(d.data(), s.data, s.bytes);
        spoiled.add(std::string(s.name), std::span<const std::uint8_t>(d), s.rows, s.cols);
      }
    }
    EXPECT_THAT(f.open_error(spoiled.serialize(f.info)),
                HasSubstr(fmt::format("section '{}': element", name)));
  }
}

TEST(CacheWriter, RefusesBadSections) {
  CacheWriter w;
  const std::vector<float> x(6, 1.0f);
  EXPECT_THROW(w.add("a", std::span<const float>(x), 4, 2), mimic::Error);
  w.add("a", std::span<const float>(x), 3, 2);
  EXPECT_THROW(w.add("a", std::span<const float>(x), 3, 2), mimic::Error);
  EXPECT_THROW(w.add(std::string(60, 'n'), std::span<const float>(x), 3, 2), mimic::Error);
  EXPECT_THROW(w.add("", std::span<const float>(x), 3, 2), mimic::Error);
}

namespace {
// The resident kilobytes of this process's mappings of `file` (/proc/self/smaps), -1 when none.
long resident_kb(const fs::path& file) {
  std::ifstream in("/proc/self/smaps");
  long kb = -1;
  bool in_file = false;
  for (std::string line; std::getline(in, line);) {
    if (line.find('-') < line.find(' ') && line.find(' ') != std::string::npos &&
        std::isxdigit(static_cast<unsigned char>(line[0]))) {
      in_file =
          line.size() >= file.string().size() &&
          line.compare(line.size() - file.string().size(), std::string::npos, file.string()) == 0;
      continue;
    }
    if (in_file && line.starts_with("Rss:")) kb = std::max(kb, 0L) + std::stol(line.substr(4));
  }
  return kb;
}
}  // namespace

TEST(Cache, ReleasedPagesLeaveTheResidentSetAndReadTheSame) {
  const Fixture f;
  const fs::path p = fs::canonical(f.write("torus.mimic", f.bytes));
  const CharacterCache c = CharacterCache::open(p);
  const long before = resident_kb(p);
  ASSERT_GT(before, 0) << "the cache is not mapped, or /proc/self/smaps cannot be read";
  std::vector<float> rest(c.rest().begin(), c.rest().end());
  c.release_resident();
  EXPECT_EQ(resident_kb(p), 0);
  // Still mapped, and the same bytes come back (from the page cache) when read.
  EXPECT_TRUE(std::equal(rest.begin(), rest.end(), c.rest().begin(), c.rest().end()));
  EXPECT_GT(resident_kb(p), 0);
  EXPECT_EQ(c.section_f64("solver.test", 2, 3)[5], 6.5);
}
