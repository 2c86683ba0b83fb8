#pragma once
// The cache file's on-disk layout (cache.hpp describes it), shared by its writer (the bake,
// cache_writer.cpp) and its loader (the runtime, cache.cpp). Internal to firmware/deform.
#include <cstddef>
#include <cstdint>

#include "firmware/deform/cache.hpp"

namespace mimic::deform::cache_format {

inline constexpr char kMagic[8] = {'M', 'I', 'M', 'I', 'C', 'B', 'K', '1'};
inline constexpr std::uint32_t kByteOrderMark = 0x01020304u;

// The on-disk header: 128 bytes, host (little-endian) byte order, checked by a mark.
struct FileHeader {
  char magic[8];
  std::uint32_t version;
  std::uint32_t byte_order;
  std::uint64_t file_size;
  std::uint64_t source_hash;
  BakeParams params;
  std::uint32_t section_count;
  std::uint32_t header_size;
  std::uint64_t table_offset;
  std::uint64_t table_checksum;
  std::uint8_t reserved[48];
  std::uint64_t header_checksum;  // XXH3 of the 120 bytes above
};
static_assert(sizeof(FileHeader) == 128);
inline constexpr std::size_t kHeaderChecked = offsetof(FileHeader, header_checksum);

struct FileSection {
  char name[kSectionNameBytes];
  std::uint32_t type;
  std::uint32_t reserved;
  std::int64_t rows;
  std::int64_t cols;
  std::uint64_t offset;
  std::uint64_t bytes;
  std::uint64_t checksum;  // XXH3 of the section's bytes
};
static_assert(sizeof(FileSection) == 88);

inline std::size_t element_size(ElementType t) {
  switch (t) {
    case ElementType::f32:
      return 4;
    case ElementType::f64:
      return 8;
    case ElementType::i32:
      return 4;
    case ElementType::u16:
      return 2;
    case ElementType::u8:
      return 1;
  }
  return 0;
}

inline const char* type_name(ElementType t) {
  switch (t) {
    case ElementType::f32:
      return "f32";
    case ElementType::f64:
      return "f64";
    case ElementType::i32:
      return "i32";
    case ElementType::u16:
      return "u16";
    case ElementType::u8:
      return "u8";
  }
  return "unknown";
}

inline std::size_t align_up(std::size_t n) {
  return (n + kCacheAlignment - 1) / kCacheAlignment * kCacheAlignment;
}

}  // namespace mimic::deform::cache_format
