#include "firmware/deform/cache_writer.hpp"

#include <algorithm>
#include <cstring>

#include <fmt/format.h>
#include <xxhash.h>

#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "firmware/deform/cache_format.hpp"

namespace mimic::deform {

using namespace cache_format;

void CacheWriter::add_bytes(std::string name, ElementType type, const void* data, std::size_t bytes,
                            std::int64_t rows, std::int64_t cols) {
  if (name.empty() || name.size() >= kSectionNameBytes)
    throw Error(fmt::format("cache section name '{}' must have 1..{} characters", name,
                            kSectionNameBytes - 1));
  if (has(name)) throw Error(fmt::format("cache section '{}' added twice", name));
  if (rows < 0 || cols < 0 || static_cast<std::size_t>(rows * cols) * element_size(type) != bytes)
    throw Error(fmt::format("cache section '{}': {} bytes do not hold {} by {} {}", name, bytes,
                            rows, cols, type_name(type)));
  Pending p{std::move(name), type, rows, cols, std::vector<std::byte>(bytes)};
  if (bytes) std::memcpy(p.bytes.data(), data, bytes);
  sections_.push_back(std::move(p));
}

void CacheWriter::add(std::string name, std::span<const float> d, std::int64_t r, std::int64_t c) {
  add_bytes(std::move(name), ElementType::f32, d.data(), d.size_bytes(), r, c);
}
void CacheWriter::add(std::string name, std::span<const double> d, std::int64_t r, std::int64_t c) {
  add_bytes(std::move(name), ElementType::f64, d.data(), d.size_bytes(), r, c);
}
void CacheWriter::add(std::string name, std::span<const std::int32_t> d, std::int64_t r,
                      std::int64_t c) {
  add_bytes(std::move(name), ElementType::i32, d.data(), d.size_bytes(), r, c);
}
void CacheWriter::add(std::string name, std::span<const std::uint16_t> d, std::int64_t r,
                      std::int64_t c) {
  add_bytes(std::move(name), ElementType::u16, d.data(), d.size_bytes(), r, c);
}
void CacheWriter::add(std::string name, std::span<const std::uint8_t> d, std::int64_t r,
                      std::int64_t c) {
  add_bytes(std::move(name), ElementType::u8, d.data(), d.size_bytes(), r, c);
}

bool CacheWriter::has(std::string_view name) const {
  return std::any_of(sections_.begin(), sections_.end(),
                     [&](const Pending& p) { return p.name == name; });
}

std::vector<std::byte> CacheWriter::serialize(const CacheInfo& info) const {
  const std::size_t table_offset = sizeof(FileHeader);
  std::size_t offset = align_up(table_offset + sections_.size() * sizeof(FileSection));
  std::vector<FileSection> table(sections_.size());
  for (std::size_t i = 0; i < sections_.size(); ++i) {
    const Pending& p = sections_[i];
    FileSection& s = table[i];
    std::memset(&s, 0, sizeof s);
    std::memcpy(s.name, p.name.data(), p.name.size());
    s.type = static_cast<std::uint32_t>(p.type);
    s.rows = p.rows;
    s.cols = p.cols;
    s.offset = offset;
    s.bytes = p.bytes.size();
    s.checksum = XXH3_64bits(p.bytes.data(), p.bytes.size());
    offset = align_up(offset + p.bytes.size());
  }
  std::vector<std::byte> out(offset, std::byte{0});
  FileHeader h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.version = kCacheFormatVersion;
  h.byte_order = kByteOrderMark;
  h.file_size = out.size();
  h.source_hash = info.source_hash;
  h.params = info.params;
  h.section_count = static_cast<std::uint32_t>(table.size());
  h.header_size = sizeof(FileHeader);
  h.table_offset = table_offset;
  h.table_checksum = XXH3_64bits(table.data(), table.size() * sizeof(FileSection));
  h.header_checksum = XXH3_64bits(&h, kHeaderChecked);
  std::memcpy(out.data(), &h, sizeof h);
  if (!table.empty())
    std::memcpy(out.data() + table_offset, table.data(), table.size() * sizeof(FileSection));
  for (std::size_t i = 0; i < sections_.size(); ++i)
    if (!sections_[i].bytes.empty())
      std::memcpy(out.data() + table[i].offset, sections_[i].bytes.data(),
                  sections_[i].bytes.size());
  return out;
}

void CacheWriter::write(const std::filesystem::path& path, const CacheInfo& info) const {
  const std::vector<std::byte> bytes = serialize(info);
  write_file_atomic(path, std::span<const std::byte>(bytes));
}

namespace {
template <typename T>
std::span<const T> all(const T* data, Eigen::Index size) {
  return {data, static_cast<std::size_t>(size)};
}
}  // namespace

CacheWriter standard_sections(const geometry::TriMesh& mesh, const ReducedSpace& space) {
  CacheWriter w;
  const Eigen::Index nv = mesh.V.rows(), nf = mesh.F.rows();
  const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> Vf = mesh.V.cast<float>();
  w.add("mesh.V", all(Vf.data(), Vf.size()), nv, 3);
  w.add("mesh.F", all(mesh.F.data(), mesh.F.size()), nf, 3);
  w.add("skin.index", all(space.skin_index.data(), space.skin_index.size()), nv, space.slots());
  w.add("skin.weight", all(space.skin_weight.data(), space.skin_weight.size()), nv, space.slots());
  const RowMatrixXf E = space.E.cast<float>();
  w.add("fields.E", all(E.data(), E.size()), nv, space.field_count());
  w.add("fields.lambda", all(space.eigenvalues.data(), space.eigenvalues.size()),
        space.field_count(), 1);
  w.add("fields.weights", all(space.field_weights.data(), space.field_weights.size()),
        space.field_count(), 1);
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> iso =
      space.isovalues;
  w.add("fields.iso", all(iso.data(), iso.size()), space.field_count(), space.isoline_count());
  static_assert(sizeof(Control) == 3 * sizeof(std::int32_t));
  w.add("controls",
        std::span(reinterpret_cast<const std::int32_t*>(space.controls.data()),
                  space.controls.size() * 3),
        space.transform_count(), 3);
  w.add("crossed.tri", all(space.crossed.data(), space.crossed.size()), space.crossed_count(), 1);
  w.add("crossed.offsets", std::span<const std::int32_t>(space.crossed_offsets),
        static_cast<std::int64_t>(space.crossed_offsets.size()), 1);
  w.add("crossed.controls", std::span<const std::int32_t>(space.crossed_controls),
        static_cast<std::int64_t>(space.crossed_controls.size()), 1);
  return w;
}

}  // namespace mimic::deform
