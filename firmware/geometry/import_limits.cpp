#include "firmware/geometry/import_limits.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstring>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/file_policy.hpp"

namespace mimic::geometry {
namespace fs = std::filesystem;

namespace {

// Enough for any real PLY header and a GLB's JSON chunk (glTF JSON without embedded data).
constexpr std::size_t kHeadBytes = std::size_t{4} << 20;

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

bool to_u64(std::string_view s, std::uint64_t& v) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size();
}

std::uint64_t ply_type_bytes(std::string_view t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 1;  // unknown: assimp refuses it; count it as the least
}

void fail_count(const fs::path& where, int line, std::string_view what, std::uint64_t count,
                std::uint64_t least, std::uintmax_t size) {
  throw error_at(line > 0 ? fmt::format("{}:{}", where.string(), line) : where.string(),
                 fmt::format("declares {} {} of at least {} bytes each, but the file has {} bytes "
                             "(expected counts the file can hold)",
                             count, what, least, size));
}

// Where the header's end starts: the first "end_header" that is a line of its own (trailing
// blanks or a CR allowed, as assimp reads it), or npos. assimp loops for ever on a header whose
// end_header has another character before or after it on its line (fuzz_mesh found
// "end_header`" and "send_header"), as on one with none.
std::size_t ply_header_end(std::string_view head) {
  constexpr std::string_view kEnd = "end_header";
  for (std::size_t at = head.find(kEnd); at != std::string_view::npos;
       at = head.find(kEnd, at + 1)) {
    if (at > 0 && head[at - 1] != '\n') continue;
    std::size_t i = at + kEnd.size();
    while (i < head.size() && (head[i] == ' ' || head[i] == '\t' || head[i] == '\r')) ++i;
    if (i == head.size() || head[i] == '\n') return at;
  }
  return std::string_view::npos;
}

void check_ply(std::string_view head, std::uintmax_t size, const fs::path& where) {
  const std::size_t end = ply_header_end(head);
  // The header is text: assimp's PLY loader loops for ever on a NUL or other control byte in it
  // (fuzz_mesh found one in a property's name). Checked up to the header's end, or without one up
  // to the first "end_header" (which a control byte may be what keeps from being a line).
  const std::size_t any_end = head.find("end_header");
  const std::size_t text_end = end != std::string_view::npos       ? end
                               : any_end != std::string_view::npos ? any_end
                                                                   : 0;
  for (std::size_t i = 0; i < text_end; ++i) {
    const auto c = static_cast<unsigned char>(head[i]);
    if (c < 0x20 && c != '\n' && c != '\r' && c != '\t')
      throw error_at(where.string(), fmt::format("byte {} of the PLY header is {:#04x}: expected a "
                                                 "text header",
                                                 i, c));
  }
  if (end == std::string_view::npos) {
    // Not left to assimp: its PLY loader loops for ever on a header that never ends (fuzz_mesh
    // found "ply", "format", "element" and "property" lines and then none).
    if (head.size() >= size)
      throw error_at(where.string(), "no PLY end_header line: expected a header ending in one");
    throw error_at(where.string(),
                   fmt::format("no PLY end_header line in the first {} bytes", head.size()));
  }
  bool ascii = true;
  struct Element {
    std::string_view name;
    std::uint64_t count = 0;
    std::uint64_t least = 0;
    int line = 0;
  };
  std::vector<Element> elements;
  int line_no = 0;
  std::size_t pos = 0;
  while (pos < end) {
    std::size_t nl = head.find('\n', pos);
    if (nl == std::string_view::npos || nl > end) nl = end;
    const auto w = words(head.substr(pos, nl - pos));
    ++line_no;
    pos = nl + 1;
    if (w.empty()) continue;
    if (w[0] == "format" && w.size() > 1) ascii = w[1] == "ascii";
    if (w[0] == "element" && w.size() >= 3) {
      Element e;
      e.name = w[1];
      e.line = line_no;
      if (!to_u64(w[2], e.count))
        throw error_at(fmt::format("{}:{}", where.string(), line_no),
                       fmt::format("element '{}' has count '{}', expected a number", w[1], w[2]));
      elements.push_back(e);
    }
    if (w[0] == "property" && !elements.empty()) {
      // ASCII: a value and a separator at least; binary: the type's size (a list: its count).
      const std::uint64_t bytes = ascii ? 2
                                        : ply_type_bytes(w.size() > 2 && w[1] == "list" ? w[2]
                                                         : w.size() > 1                 ? w[1]
                                                                                        : "");
      elements.back().least += bytes;
    }
  }
  const std::uintmax_t body = size > end ? size - end : 0;
  std::uintmax_t need = 0;
  for (const Element& e : elements) {
    const std::uint64_t least = std::max<std::uint64_t>(e.least, 1);
    if (e.count > body / least) fail_count(where, e.line, e.name, e.count, least, size);
    need += e.count * least;
    if (need > body) fail_count(where, e.line, e.name, e.count, least, size);
  }
}

void check_stl(std::string_view head, std::uintmax_t size, const fs::path& where) {
  // ASCII STL starts with "solid" and has no count; a binary one may start so too (its 80-byte
  // header is free text), so a count is checked whenever the size is not that of an ASCII file's
  // obvious form: 84 bytes of header and count, then 50 bytes a triangle.
  if (head.size() < 84) return;
  const bool maybe_ascii = head.substr(0, 5) == "solid" &&
                           head.substr(0, std::min<std::size_t>(head.size(), 512)).find("facet") !=
                               std::string_view::npos;
  if (maybe_ascii) return;
  std::uint32_t n = 0;
  std::memcpy(&n, head.data() + 80, 4);  // little-endian, as x86 and ARM boards read it
  if (std::uint64_t{n} * 50 > size - 84) fail_count(where, 0, "triangles", n, 50, size);
}

// Every "KEY": NUMBER in a JSON text.
std::vector<std::uint64_t> json_numbers(std::string_view json, std::string_view key) {
  std::vector<std::uint64_t> out;
  const std::string quoted = fmt::format("\"{}\"", key);
  for (std::size_t p = json.find(quoted); p != std::string_view::npos;
       p = json.find(quoted, p + 1)) {
    std::size_t i = p + quoted.size();
    while (i < json.size() && (std::isspace(static_cast<unsigned char>(json[i])) || json[i] == ':'))
      ++i;
    std::size_t j = i;
    while (j < json.size() && std::isdigit(static_cast<unsigned char>(json[j]))) ++j;
    std::uint64_t v = 0;
    if (j > i && !to_u64(json.substr(i, j - i), v)) v = UINT64_MAX;  // too many digits
    if (j > i) out.push_back(v);
  }
  return out;
}

// Every "uri": "X" that names a file (not a data: URI).
std::vector<std::string> json_uris(std::string_view json) {
  std::vector<std::string> out;
  const std::string_view quoted = "\"uri\"";
  for (std::size_t p = json.find(quoted); p != std::string_view::npos;
       p = json.find(quoted, p + 1)) {
    const std::size_t open = json.find('"', p + quoted.size());
    if (open == std::string_view::npos) break;
    const std::size_t close = json.find('"', open + 1);
    if (close == std::string_view::npos) break;
    const std::string_view uri = json.substr(open + 1, close - open - 1);
    if (!uri.starts_with("data:")) out.emplace_back(uri);
  }
  return out;
}

void check_gltf_json(std::string_view json, std::uintmax_t available, const fs::path& where) {
  for (const std::uint64_t n : json_numbers(json, "count"))
    if (n > available) fail_count(where, 0, "accessor elements", n, 1, available);
  for (const std::uint64_t n : json_numbers(json, "byteLength"))
    if (n > available) fail_count(where, 0, "buffer bytes", n, 1, available);
}

}  // namespace

void check_declared_counts(std::string_view extension, std::string_view head, std::uintmax_t size,
                           const fs::path& where) {
  std::string ext(extension);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".ply") {
    check_ply(head, size, where);
  } else if (ext == ".stl") {
    check_stl(head, size, where);
  } else if (ext == ".glb") {
    // 12-byte header, then the JSON chunk (length, type, text), then the binary chunk.
    if (head.size() < 20 || head.substr(0, 4) != "glTF") return;  // assimp names the problem
    std::uint32_t json_len = 0;
    std::memcpy(&json_len, head.data() + 12, 4);
    if (json_len > size - 20) fail_count(where, 0, "bytes of JSON", json_len, 1, size);
    check_gltf_json(head.substr(20, std::min<std::size_t>(json_len, head.size() - 20)), size,
                    where);
  } else if (ext == ".gltf") {
    // The data lives in the files the JSON names (or in data: URIs inside it).
    std::uintmax_t available = size;
    for (const std::string& uri : json_uris(head)) {
      std::error_code ec;
      const auto s = fs::file_size(where.parent_path() / uri, ec);
      if (!ec) available += s;
    }
    check_gltf_json(head, available, where);
  }
}

void check_declared_counts(const fs::path& path) {
  const std::uintmax_t size = check_input_file(path, input_limit::mesh);
  const std::string head = read_regular_file_head(path, input_limit::mesh, kHeadBytes);
  check_declared_counts(path.extension().string(), head, size, path);
}

}  // namespace mimic::geometry
