#include "firmware/geometry/mesh_io.hpp"

#include <charconv>
#include <cmath>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/file_policy.hpp"

namespace mimic::geometry {
namespace {

// Whitespace-separated tokens with line numbers; '#' starts a comment to the end of the line.
class Tokens {
 public:
  Tokens(std::string_view text, std::string where) : text_(text), where_(std::move(where)) {}

  std::string_view next(const char* expected) {
    skip();
    if (pos_ >= text_.size())
      throw error_at(where_, fmt::format("unexpected end of file, expected {}", expected));
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_]) && text_[pos_] != '#') ++pos_;
    return text_.substr(start, pos_ - start);
  }
  long long integer(const char* expected, long long lo, long long hi) {
    const std::string_view t = next(expected);
    long long v = 0;
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || p != t.data() + t.size() || v < lo || v > hi)
      throw error_at(at(),
                     fmt::format("'{}' is not {} (an integer in {}..{})", t, expected, lo, hi));
    return v;
  }
  double real(const char* expected) {
    const std::string_view token = next(expected);
    // from_chars: no locale, no copy; it takes no leading '+', which an OFF writer may print.
    const char* begin = token.data();
    const char* end = token.data() + token.size();
    if (begin != end && *begin == '+') ++begin;
    double v = 0.0;
    const auto [p, ec] = std::from_chars(begin, end, v);
    if (ec != std::errc() || p != end)
      throw error_at(at(), fmt::format("'{}' is not {} (a number)", token, expected));
    // from_chars takes "nan" and "inf"; they (and 1e300, whose square is infinite) would poison
    // every length and area downstream.
    if (!std::isfinite(v) || std::abs(v) > kMaxCoordinate)
      throw error_at(at(), fmt::format("'{}' is not {} (a finite number of magnitude at most {:g})",
                                       token, expected, kMaxCoordinate));
    return v;
  }
  std::string at() const { return fmt::format("{}:{}", where_, line_); }
  void skip_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
  void skip() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') ++line_;
      if (c == '#') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else if (is_space(c)) {
        ++pos_;
      } else {
        return;
      }
    }
  }
  std::string_view text_;
  std::string where_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

}  // namespace

void write_off(const std::filesystem::path& path, const TriMesh& mesh) {
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "OFF\n{} {} 0\n", mesh.vertex_count(), mesh.face_count());
  for (int v = 0; v < mesh.vertex_count(); ++v)
    fmt::format_to(std::back_inserter(out), "{} {} {}\n", mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2));
  for (int f = 0; f < mesh.face_count(); ++f)
    fmt::format_to(std::back_inserter(out), "3 {} {} {}\n", mesh.F(f, 0), mesh.F(f, 1),
                   mesh.F(f, 2));
  write_file_atomic(path, std::string_view(out.data(), out.size()));
}

TriMesh read_off(const std::filesystem::path& path) {
  const std::string text = read_regular_file(path, input_limit::mesh);
  Tokens in(text, path.string());
  const std::string_view magic = in.next("the OFF header");
  if (magic != "OFF")
    throw error_at(in.at(), fmt::format("expected 'OFF' at the start, found '{}'", magic));
  // Sizes are bounded by what the file could hold (a vertex needs at least 6 bytes) before any
  // allocation.
  const long long limit = static_cast<long long>(text.size() / 6 + 1);
  const long long nv = in.integer("the vertex count", 0, limit);
  const long long nf = in.integer("the face count", 0, limit);
  in.integer("the edge count", 0, 1ll << 40);
  TriMesh mesh;
  mesh.V.resize(nv, 3);
  for (long long v = 0; v < nv; ++v)
    for (int c = 0; c < 3; ++c) mesh.V(v, c) = in.real("a vertex coordinate");
  std::vector<int> faces;
  faces.reserve(static_cast<std::size_t>(nf) * 3);
  std::vector<int> poly;
  for (long long f = 0; f < nf; ++f) {
    const long long n = in.integer("a polygon's vertex count", 3, 1 << 16);
    poly.resize(static_cast<std::size_t>(n));
    for (auto& i : poly) i = static_cast<int>(in.integer("a vertex index", 0, nv - 1));
    in.skip_line();  // optional colour values follow the indices on the polygon's line
    for (std::size_t k = 1; k + 1 < poly.size(); ++k)  // a fan of the polygon's triangles
      faces.insert(faces.end(), {poly[0], poly[k], poly[k + 1]});
  }
  mesh.F = Eigen::Map<const Faces>(faces.data(), static_cast<Eigen::Index>(faces.size() / 3), 3);
  return mesh;
}

}  // namespace mimic::geometry
