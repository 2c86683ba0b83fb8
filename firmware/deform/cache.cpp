#include "firmware/deform/cache.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <thread>
#include <unordered_set>

#include <fmt/format.h>
#include <xxhash.h>

#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/file_policy.hpp"
#include "firmware/deform/cache_format.hpp"

namespace mimic::deform {

using namespace cache_format;

namespace {

// A read-only private mapping of a whole file, unmapped on destruction.
struct Mapping {
  const std::byte* data = nullptr;
  std::size_t size = 0;
  Mapping() = default;
  Mapping(const Mapping&) = delete;
  Mapping& operator=(const Mapping&) = delete;
  ~Mapping() {
    if (data) munmap(const_cast<std::byte*>(data), size);
  }
};

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) close(fd);
  }
};

}  // namespace

// ---------------------------------------------------------------------------------------------
std::uint64_t source_hash(std::span<const std::byte> mesh_file_bytes, const BakeParams& params) {
  XXH3_state_t* state = XXH3_createState();
  if (!state) throw Error("source_hash: out of memory");
  XXH3_64bits_reset(state);
  XXH3_64bits_update(state, mesh_file_bytes.data(), mesh_file_bytes.size());
  XXH3_64bits_update(state, &params, sizeof params);
  const std::uint64_t h = XXH3_64bits_digest(state);
  XXH3_freeState(state);
  return h;
}

std::uint64_t source_hash(const std::filesystem::path& mesh_file, const BakeParams& params) {
  const std::string bytes = read_regular_file(mesh_file, input_limit::mesh);
  return source_hash(std::as_bytes(std::span(bytes.data(), bytes.size())), params);
}

// ---------------------------------------------------------------------------------------------
// ---------------------------------------------------------------------------------------------
struct CharacterCache::State {
  std::filesystem::path path;
  Mapping map;
  CacheInfo info;
  std::vector<SectionView> sections;
  int vertices = 0, faces = 0, fields = 0, isolines = 0, transforms = 0, crossed = 0, slots = 0;
  std::span<const float> rest, weight, fields_E;
  std::span<const std::int32_t> F;
  std::span<const std::uint16_t> index;

  Error fail(const std::string& what) const { return error_at(path.string(), what); }
};

namespace {

void check_header(const CharacterCache::State& s, FileHeader& h) {
  if (s.map.size < sizeof(FileHeader))
    throw s.fail(fmt::format("truncated cache: {} bytes, a header alone needs {}", s.map.size,
                             sizeof(FileHeader)));
  std::memcpy(&h, s.map.data, sizeof h);
  if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0)
    throw s.fail("not a mimic character cache (bad magic; expected \"MIMICBK1\")");
  if (h.byte_order != kByteOrderMark)
    throw s.fail(
        fmt::format("cache written with another byte order (mark {:#010x}, expected "
                    "{:#010x}); bake it again on this machine",
                    h.byte_order, kByteOrderMark));
  if (h.version != kCacheFormatVersion)
    throw s.fail(fmt::format("cache format version {}, this build reads version {}; bake it again",
                             h.version, kCacheFormatVersion));
  if (XXH3_64bits(&h, kHeaderChecked) != h.header_checksum)
    throw s.fail("corrupted cache: the header checksum does not match");
  if (h.file_size != s.map.size)
    throw s.fail(fmt::format("truncated or padded cache: the header says {} bytes, the file has {}",
                             h.file_size, s.map.size));
  if (h.header_size != sizeof(FileHeader) || h.table_offset != sizeof(FileHeader))
    throw s.fail(fmt::format("corrupted cache: header size {} / table offset {}, expected {}",
                             h.header_size, h.table_offset, sizeof(FileHeader)));
  const std::size_t room = (s.map.size - sizeof(FileHeader)) / sizeof(FileSection);
  if (h.section_count > room)
    throw s.fail(fmt::format("corrupted cache: {} sections do not fit in {} bytes", h.section_count,
                             s.map.size));
  if (XXH3_64bits(s.map.data + h.table_offset, h.section_count * sizeof(FileSection)) !=
      h.table_checksum)
    throw s.fail("corrupted cache: the section table checksum does not match");
}

void check_sections(CharacterCache::State& s, const FileHeader& h) {
  const auto* table = reinterpret_cast<const FileSection*>(s.map.data + h.table_offset);
  const std::size_t table_end = h.table_offset + h.section_count * sizeof(FileSection);
  std::unordered_set<std::string_view> names;
  for (std::uint32_t i = 0; i < h.section_count; ++i) {
    const FileSection& e = table[i];
    const std::size_t len = strnlen(e.name, kSectionNameBytes);
    if (len == 0 || len == kSectionNameBytes)
      throw s.fail(fmt::format("corrupted cache: section {} has no valid name", i));
    const std::string_view name(e.name, len);
    if (!names.insert(name).second)
      throw s.fail(fmt::format("corrupted cache: section '{}' appears twice", name));
    const auto type = static_cast<ElementType>(e.type);
    const std::size_t es = element_size(type);
    if (es == 0) throw s.fail(fmt::format("section '{}': unknown element type {}", name, e.type));
    const auto max = static_cast<std::int64_t>(s.map.size);
    if (e.rows < 0 || e.cols < 0 || e.rows > max || e.cols > max ||
        (e.cols != 0 && e.rows > max / e.cols) ||
        static_cast<std::uint64_t>(e.rows * e.cols) * es != e.bytes)
      throw s.fail(fmt::format("corrupted cache: section '{}' claims {} by {} {} in {} bytes", name,
                               e.rows, e.cols, type_name(type), e.bytes));
    if (e.offset % kCacheAlignment != 0 || e.offset < table_end || e.offset > s.map.size ||
        e.bytes > s.map.size - e.offset)
      throw s.fail(
          fmt::format("truncated or corrupted cache: section '{}' at {} (+{} bytes) is "
                      "outside the {} byte file or misaligned",
                      name, e.offset, e.bytes, s.map.size));
    const std::byte* data = s.map.data + e.offset;
    s.sections.push_back({name, type, e.rows, e.cols, data, static_cast<std::size_t>(e.bytes)});
  }
  // Checksums last, on two threads (the bulk of a load is hashing ~30 MB): sections go to the
  // less loaded thread, largest first; the first bad section in table order is reported.
  std::vector<std::uint32_t> order(h.section_count);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return table[a].bytes > table[b].bytes;
  });
  std::array<std::vector<std::uint32_t>, 2> share;
  std::array<std::uint64_t, 2> load{0, 0};
  for (const std::uint32_t i : order) {
    const int t = load[0] <= load[1] ? 0 : 1;
    share[static_cast<std::size_t>(t)].push_back(i);
    load[static_cast<std::size_t>(t)] += table[i].bytes;
  }
  std::vector<char> bad(h.section_count, 0);
  auto check = [&](const std::vector<std::uint32_t>& list) {
    for (const std::uint32_t i : list)
      bad[i] = XXH3_64bits(s.map.data + table[i].offset, table[i].bytes) != table[i].checksum;
  };
  std::thread helper(check, std::cref(share[1]));
  check(share[0]);
  helper.join();
  for (std::uint32_t i = 0; i < h.section_count; ++i)
    if (bad[i])
      throw s.fail(fmt::format("corrupted cache: the checksum of section '{}' does not match",
                               s.sections[i].name));
}

}  // namespace

CharacterCache::CharacterCache(std::unique_ptr<State> state) : state_(std::move(state)) {}
CharacterCache::CharacterCache(CharacterCache&&) noexcept = default;
CharacterCache& CharacterCache::operator=(CharacterCache&&) noexcept = default;
CharacterCache::~CharacterCache() = default;

namespace {

void map_file(CharacterCache::State& s) {
  Fd fd{open(s.path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (fd.fd < 0)
    throw error_at(s.path.string(), fmt::format("cannot open the cache: {}", std::strerror(errno)),
                   ErrorKind::no_input);
  struct stat st {};
  if (fstat(fd.fd, &st) != 0)
    throw s.fail(fmt::format("cannot stat the cache: {}", std::strerror(errno)));
  if (!S_ISREG(st.st_mode))
    throw error_at(
        s.path.string(),
        fmt::format("is {}, not a regular file (expected a cache)", file_type_name(st.st_mode)),
        ErrorKind::no_input);
  if (static_cast<std::uintmax_t>(st.st_size) > input_limit::cache)
    throw s.fail(
        fmt::format("{} bytes, more than the {} a cache may have", st.st_size, input_limit::cache));
  if (st.st_size == 0) throw s.fail("truncated cache: the file is empty");
  void* p = mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ,
                 MAP_PRIVATE | MAP_POPULATE, fd.fd, 0);
  if (p == MAP_FAILED) throw s.fail(fmt::format("cannot map the cache: {}", std::strerror(errno)));
  s.map.data = static_cast<const std::byte*>(p);
  s.map.size = static_cast<std::size_t>(st.st_size);
}

}  // namespace

CharacterCache CharacterCache::open(const std::filesystem::path& path,
                                    const CacheOpenOptions& options) {
  auto state = std::make_unique<State>();
  state->path = path;
  map_file(*state);
  FileHeader h;
  check_header(*state, h);
  check_sections(*state, h);
  state->info = {h.version, h.source_hash, h.params, h.file_size};
  if (options.source_mesh) {
    const std::uint64_t now = source_hash(*options.source_mesh, h.params);
    if (now != h.source_hash)
      throw state->fail(
          fmt::format("stale cache: {} or the bake parameters changed since the bake "
                      "(hash {:016x}, cache has {:016x}); bake it again",
                      options.source_mesh->string(), now, h.source_hash));
  }
  CharacterCache cache(std::move(state));
  cache.bind_standard_sections();
  return cache;
}

// The bake's sections must be present, agree in shape, and index within range: after this the
// runtime trusts them without further checks.
void CharacterCache::bind_standard_sections() {
  State& s = *state_;
  s.rest = section_f32("mesh.V", -1, 3);
  s.vertices = static_cast<int>(s.rest.size() / 3);
  s.F = section_i32("mesh.F", -1, 3);
  s.faces = static_cast<int>(s.F.size() / 3);
  const SectionView& controls = section("controls");
  s.transforms = static_cast<int>(controls.rows);
  section_i32("controls", -1, 3);
  s.index = section_u16("skin.index", s.vertices, -1);
  s.slots = static_cast<int>(section("skin.index").cols);
  s.weight = section_f32("skin.weight", s.vertices, s.slots);
  s.fields_E = section_f32("fields.E", s.vertices, -1);
  s.fields = static_cast<int>(section("fields.E").cols);
  section_f64("fields.lambda", s.fields, 1);
  section_f64("fields.weights", s.fields, 1);
  s.isolines = static_cast<int>(section("fields.iso").cols);
  section_f64("fields.iso", s.fields, -1);
  const auto tri = section_i32("crossed.tri", -1, 1);
  s.crossed = static_cast<int>(tri.size());
  const auto offsets = section_i32("crossed.offsets", s.crossed + 1, 1);
  const auto crossed_controls = section_i32("crossed.controls", -1, 1);
  if (s.vertices < 3 || s.faces < 1 || s.transforms < 1 || s.slots < 1)
    throw s.fail(fmt::format("cache holds an empty character ({} vertices, {} faces, {} controls)",
                             s.vertices, s.faces, s.transforms));
  for (const std::int32_t f : s.F)
    if (f < 0 || f >= s.vertices)
      throw s.fail(fmt::format("section 'mesh.F': vertex index {} out of range", f));
  for (const std::uint16_t i : s.index)
    if (i >= s.transforms)
      throw s.fail(fmt::format("section 'skin.index': control {} out of range", i));
  for (const std::int32_t t : tri)
    if (t < 0 || t >= s.faces)
      throw s.fail(fmt::format("section 'crossed.tri': face {} out of range", t));
  for (std::size_t i = 0; i + 1 < offsets.size(); ++i)
    if (offsets[i] < 0 || offsets[i] > offsets[i + 1])
      throw s.fail("section 'crossed.offsets' is not ascending");
  if (offsets.front() != 0 || static_cast<std::size_t>(offsets.back()) != crossed_controls.size())
    throw s.fail("section 'crossed.offsets' does not span 'crossed.controls'");
  for (const std::int32_t c : crossed_controls)
    if (c < 0 || c >= s.transforms)
      throw s.fail(fmt::format("section 'crossed.controls': control {} out of range", c));
  check_values();
}

namespace {

// The first element of `v` that is not finite, or -1.
template <typename T>
std::ptrdiff_t first_not_finite(std::span<const T> v) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) return static_cast<std::ptrdiff_t>(i);
  return -1;
}

}  // namespace

// Checksums say the bytes are the ones written, not that the writer (or whoever forged the
// checksums) wrote usable values: a NaN rest position or a row of skin weights that does not sum
// to one would poison every frame the kiosk renders.
void CharacterCache::check_values() const {
  const State& s = *state_;
  auto finite = [&](std::string_view name, auto values) {
    const std::ptrdiff_t i = first_not_finite(values);
    if (i >= 0)
      throw s.fail(fmt::format("section '{}': element {} is {}, expected a finite number", name, i,
                               values[static_cast<std::size_t>(i)]));
  };
  finite("mesh.V", s.rest);
  for (std::size_t i = 0; i < s.rest.size(); ++i)
    if (std::abs(s.rest[i]) > 1e9f)
      throw s.fail(fmt::format("section 'mesh.V': coordinate {} of vertex {} is {}, beyond 1e9",
                               i % 3, i / 3, s.rest[i]));
  finite("skin.weight", s.weight);
  finite("fields.E", s.fields_E);
  finite("fields.lambda", section_f64("fields.lambda", s.fields, 1));
  finite("fields.weights", section_f64("fields.weights", s.fields, 1));
  finite("fields.iso", section_f64("fields.iso", s.fields, -1));
  const auto slots = static_cast<std::size_t>(s.slots);
  for (std::size_t v = 0; v < static_cast<std::size_t>(s.vertices); ++v) {
    double sum = 0;
    for (std::size_t k = 0; k < slots; ++k) {
      const float w = s.weight[v * slots + k];
      if (w < -1e-6f || w > 1.0f + 1e-6f)
        throw s.fail(
            fmt::format("section 'skin.weight': weight {} of vertex {} is {}, expected "
                        "0 .. 1",
                        k, v, w));
      sum += w;
    }
    // float weights written from doubles: a few ulps of float per slot.
    if (std::abs(sum - 1.0) > 1e-4)
      throw s.fail(
          fmt::format("section 'skin.weight': the weights of vertex {} sum to {}, "
                      "expected 1",
                      v, sum));
  }
}

const std::filesystem::path& CharacterCache::path() const {
  return state_->path;
}
void CharacterCache::release_resident() const {
  // Nothing to lose: the mapping is read-only and private, never written, so a dropped page is
  // the file's page again. A failure (EINVAL on an odd kernel) only leaves the pages resident.
  if (state_->map.data)
    ::madvise(const_cast<std::byte*>(state_->map.data), state_->map.size, MADV_DONTNEED);
}

const CacheInfo& CharacterCache::info() const {
  return state_->info;
}
int CharacterCache::vertex_count() const {
  return state_->vertices;
}
int CharacterCache::face_count() const {
  return state_->faces;
}
int CharacterCache::field_count() const {
  return state_->fields;
}
int CharacterCache::isoline_count() const {
  return state_->isolines;
}
int CharacterCache::transform_count() const {
  return state_->transforms;
}
int CharacterCache::crossed_count() const {
  return state_->crossed;
}
std::span<const float> CharacterCache::rest() const {
  return state_->rest;
}
std::span<const std::int32_t> CharacterCache::faces() const {
  return state_->F;
}
std::span<const float> CharacterCache::fields() const {
  return state_->fields_E;
}

BlendSkin CharacterCache::skin() const {
  const State& s = *state_;
  return {s.vertices, s.slots, s.transforms, s.rest, s.index, s.weight};
}

bool CharacterCache::has_section(std::string_view name) const {
  return std::any_of(state_->sections.begin(), state_->sections.end(),
                     [&](const SectionView& v) { return v.name == name; });
}

const SectionView& CharacterCache::section(std::string_view name) const {
  for (const SectionView& v : state_->sections)
    if (v.name == name) return v;
  throw state_->fail(
      fmt::format("the cache has no section '{}'; bake it again with this build", name));
}

std::span<const SectionView> CharacterCache::sections() const {
  return state_->sections;
}

namespace {

template <typename T>
std::span<const T> typed(const CharacterCache::State& s, const SectionView& v, ElementType want,
                         std::int64_t rows, std::int64_t cols) {
  if (v.type != want)
    throw s.fail(fmt::format("section '{}' holds {}, expected {}", v.name, type_name(v.type),
                             type_name(want)));
  if ((rows >= 0 && v.rows != rows) || (cols >= 0 && v.cols != cols))
    throw s.fail(fmt::format("section '{}' is {} by {}, expected {} by {}", v.name, v.rows, v.cols,
                             rows >= 0 ? fmt::to_string(rows) : std::string("any"),
                             cols >= 0 ? fmt::to_string(cols) : std::string("any")));
  return {reinterpret_cast<const T*>(v.data), v.bytes / sizeof(T)};
}

}  // namespace

std::span<const double> CharacterCache::section_f64(std::string_view n, std::int64_t r,
                                                    std::int64_t c) const {
  return typed<double>(*state_, section(n), ElementType::f64, r, c);
}
std::span<const float> CharacterCache::section_f32(std::string_view n, std::int64_t r,
                                                   std::int64_t c) const {
  return typed<float>(*state_, section(n), ElementType::f32, r, c);
}
std::span<const std::int32_t> CharacterCache::section_i32(std::string_view n, std::int64_t r,
                                                          std::int64_t c) const {
  return typed<std::int32_t>(*state_, section(n), ElementType::i32, r, c);
}
std::span<const std::uint16_t> CharacterCache::section_u16(std::string_view n, std::int64_t r,
                                                           std::int64_t c) const {
  return typed<std::uint16_t>(*state_, section(n), ElementType::u16, r, c);
}
std::span<const std::uint8_t> CharacterCache::section_u8(std::string_view n, std::int64_t r,
                                                         std::int64_t c) const {
  return typed<std::uint8_t>(*state_, section(n), ElementType::u8, r, c);
}

geometry::TriMesh cache_mesh(const CharacterCache& cache) {
  geometry::TriMesh mesh;
  mesh.V = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>>(
               cache.rest().data(), cache.vertex_count(), 3)
               .cast<double>();
  mesh.F = Eigen::Map<const geometry::Faces>(cache.faces().data(), cache.face_count(), 3);
  return mesh;
}

}  // namespace mimic::deform
