#pragma once
// The character cache: one file per baked character, mapped (mmap) and used in place.
//
// Layout (all little-endian; sections 64-byte aligned so the runtime uses them without copying):
//   CacheHeader (128 bytes)  magic "MIMICBK1", format version, byte-order mark, file size,
//                             source hash, bake parameters, section count, table checksum,
//                             header checksum
//   SectionEntry[count]       name, element type, rows, cols, offset, byte size, checksum (XXH3)
//   sections ...              each at a multiple of 64 bytes
// The loader checks every field against the file size before it touches a section, verifies every
// checksum, and throws mimic::Error naming the file and the problem otherwise. This file is the
// runtime's side (what the board links); the bake writes caches with cache_writer.hpp.
//
// Standard sections written by the bake (names are stable; solvers add their own):
//   mesh.V          f32  #V by 3 rest positions        mesh.F         i32  #F by 3
//   skin.index      u16  #V by K                       skin.weight    f32  #V by K
//   fields.E        f32  #V by n_e                     fields.lambda  f64  n_e by 1
//   fields.weights  f64  n_e by 1 (Eq. 3)              fields.iso     f64  n_e by n_iso
//   controls        i32  T by 3 (field, isovalue, loop)
//   crossed.tri     i32  #C by 1    crossed.offsets i32 (#C+1) by 1    crossed.controls i32 n by 1
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/deform/blend.hpp"
#include "firmware/geometry/mesh.hpp"

namespace mimic::deform {

inline constexpr std::uint32_t kCacheFormatVersion = 1;
inline constexpr std::size_t kCacheAlignment = 64;
inline constexpr std::size_t kSectionNameBytes = 40;  // including the terminating zero

enum class ElementType : std::uint32_t { f32 = 1, f64 = 2, i32 = 3, u16 = 4, u8 = 5 };

// The bake's parameters, stored in the header (and hashed into source_hash).
struct BakeParams {
  std::int32_t fields = 8;
  std::int32_t isolines = 10;
  std::int32_t control_mode = 0;  // ControlMode
  std::int32_t reserved = 0;
};

// What the header says about the bake.
struct CacheInfo {
  std::uint32_t version = kCacheFormatVersion;
  std::uint64_t source_hash = 0;  // source_hash(mesh file bytes, params)
  BakeParams params;
  std::uint64_t file_size = 0;
};

// XXH3-64 of the source mesh file's bytes followed by the bake parameters: a cache is stale when
// either changed.
std::uint64_t source_hash(std::span<const std::byte> mesh_file_bytes, const BakeParams& params);
// The same, reading the mesh file (throws mimic::Error naming it when it cannot be read).
std::uint64_t source_hash(const std::filesystem::path& mesh_file, const BakeParams& params);

struct CacheOpenOptions {
  // When given, the cache is refused as stale unless its source hash matches this mesh file.
  std::optional<std::filesystem::path> source_mesh;
};

// Shape and type of one section.
struct SectionView {
  std::string_view name;
  ElementType type;
  std::int64_t rows = 0;
  std::int64_t cols = 0;
  const std::byte* data = nullptr;
  std::size_t bytes = 0;
};

// A loaded, validated, memory-mapped cache. Movable, not copyable; spans stay valid while it lives.
class CharacterCache {
 public:
  // Maps and validates `path`; throws mimic::Error naming the file and what is wrong.
  static CharacterCache open(const std::filesystem::path& path,
                             const CacheOpenOptions& options = {});

  CharacterCache(CharacterCache&&) noexcept;
  CharacterCache& operator=(CharacterCache&&) noexcept;
  ~CharacterCache();

  const std::filesystem::path& path() const;
  const CacheInfo& info() const;

  // Lets go of the mapping's resident pages (madvise MADV_DONTNEED on a read-only private file
  // mapping): the process's resident set shrinks by what open() and the preparation touched,
  // the spans stay valid, and the next read of a page faults it in again from the page cache
  // (a minor fault; a disk read only if the kernel evicted it). For a program that keeps many
  // caches mapped and uses one at a time (mimicd: every character at start, one shown).
  void release_resident() const;

  int vertex_count() const;
  int face_count() const;
  int field_count() const;
  int isoline_count() const;
  int transform_count() const;
  int crossed_count() const;

  std::span<const float> rest() const;          // #V by 3
  std::span<const std::int32_t> faces() const;  // #F by 3
  std::span<const float> fields() const;        // #V by n_e
  BlendSkin skin() const;                       // X = W R view

  // Named typed sections; each throws mimic::Error (naming the file, the section and the expected
  // type or shape) when the section is missing or of another type. Pass rows/cols >= 0 to have the
  // shape checked too.
  bool has_section(std::string_view name) const;
  const SectionView& section(std::string_view name) const;
  std::span<const double> section_f64(std::string_view name, std::int64_t rows = -1,
                                      std::int64_t cols = -1) const;
  std::span<const float> section_f32(std::string_view name, std::int64_t rows = -1,
                                     std::int64_t cols = -1) const;
  std::span<const std::int32_t> section_i32(std::string_view name, std::int64_t rows = -1,
                                            std::int64_t cols = -1) const;
  std::span<const std::uint16_t> section_u16(std::string_view name, std::int64_t rows = -1,
                                             std::int64_t cols = -1) const;
  std::span<const std::uint8_t> section_u8(std::string_view name, std::int64_t rows = -1,
                                           std::int64_t cols = -1) const;
  std::span<const SectionView> sections() const;

  struct State;  // opaque: the mapping and the parsed table (cache.cpp)

 private:
  explicit CharacterCache(std::unique_ptr<State> state);
  void bind_standard_sections();
  void check_values() const;  // finite arrays, weights in 0 .. 1 summing to 1 per vertex
  std::unique_ptr<State> state_;
};

// The cache's rest mesh in double precision (V #V by 3, F #F by 3): the vertex indices the skin,
// the solver's handles and the handle regions refer to.
geometry::TriMesh cache_mesh(const CharacterCache& cache);

}  // namespace mimic::deform
