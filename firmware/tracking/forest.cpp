#include "firmware/tracking/forest.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include <fmt/format.h>
#include <xxhash.h>

#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/file_policy.hpp"

namespace mimic::tracking {
namespace {

constexpr char kMagic[8] = {'M', 'I', 'M', 'I', 'C', 'R', 'F', '1'};
constexpr std::uint32_t kByteOrderMark = 0x01020304;
constexpr std::size_t kHeaderBytes = 256;
constexpr std::size_t kDescriptionBytes = 96;
constexpr std::uint32_t kMaxTrees = 16;
constexpr std::uint32_t kMaxNodes = 1u << 22;
constexpr std::uint32_t kMaxLeaves = 1u << 22;
constexpr std::uintmax_t kMaxFileBytes = 256u << 20;
constexpr int kMaxOffset = 2000;  // pixel metres: nothing probes further than the image

// The header, field by field (little-endian, no padding: written and read one by one).
struct Header {
  std::uint32_t version = kForestFormatVersion;
  std::uint32_t byte_order = kByteOrderMark;
  std::uint32_t trees = 0, nodes = 0, leaves = 0;
  std::uint32_t parts = kBodyParts, votes_per_leaf = kVotesPerLeaf, joints = kJointCount;
  std::uint32_t feature_width = kFeatureWidth, feature_height = kFeatureHeight;
  std::uint32_t feature_background = kFeatureBackground;
  std::uint64_t seed = 0;
  std::uint32_t frames = 0, samples = 0, max_depth = 0, features_per_node = 0;
  char description[kDescriptionBytes] = {};
  std::uint64_t payload_checksum = 0;
  std::uint64_t header_checksum = 0;  // of every byte before it
};

class Writer {
 public:
  explicit Writer(std::vector<std::byte>& out) : out_(out) {}
  template <typename T>
  void put(const T& v) {
    const auto* p = reinterpret_cast<const std::byte*>(&v);
    out_.insert(out_.end(), p, p + sizeof(T));
  }
  void put_bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::byte*>(p);
    out_.insert(out_.end(), b, b + n);
  }

 private:
  std::vector<std::byte>& out_;
};

class Reader {
 public:
  Reader(std::span<const std::byte> in, const std::string& name) : in_(in), name_(name) {}
  template <typename T>
  T get(const char* field) {
    T v{};
    get_bytes(&v, sizeof(T), field);
    return v;
  }
  void get_bytes(void* p, std::size_t n, const char* field) {
    if (at_ + n > in_.size())
      throw error_at(name_, fmt::format("truncated at {} (byte {} of {})", field, at_, in_.size()));
    std::memcpy(p, in_.data() + at_, n);
    at_ += n;
  }
  std::size_t at() const { return at_; }

 private:
  std::span<const std::byte> in_;
  const std::string& name_;
  std::size_t at_ = 0;
};

void write_header(Writer& w, const Header& h, bool with_checksum) {
  w.put_bytes(kMagic, sizeof kMagic);
  for (const std::uint32_t v :
       {h.version, h.byte_order, h.trees, h.nodes, h.leaves, h.parts, h.votes_per_leaf, h.joints,
        h.feature_width, h.feature_height, h.feature_background})
    w.put(v);
  w.put(h.seed);
  for (const std::uint32_t v : {h.frames, h.samples, h.max_depth, h.features_per_node}) w.put(v);
  w.put_bytes(h.description, kDescriptionBytes);
  w.put(h.payload_checksum);
  if (with_checksum) w.put(h.header_checksum);
}

static_assert(8 + 11 * 4 + 8 + 4 * 4 + kDescriptionBytes + 8 + 8 <= kHeaderBytes);

std::uint64_t checksum(std::span<const std::byte> bytes) {
  return XXH3_64bits(bytes.data(), bytes.size());
}

}  // namespace

std::vector<std::byte> serialize_forest(const Forest& f) {
  Header h;
  h.trees = static_cast<std::uint32_t>(f.roots.size());
  h.nodes = static_cast<std::uint32_t>(f.nodes.size());
  h.leaves = static_cast<std::uint32_t>(f.leaves.size());
  h.seed = f.info.seed;
  h.frames = f.info.frames;
  h.samples = f.info.samples;
  h.max_depth = f.info.max_depth;
  h.features_per_node = f.info.features_per_node;
  std::memcpy(h.description, f.info.description.data(),
              std::min(f.info.description.size(), kDescriptionBytes - 1));
  std::vector<std::byte> payload;
  Writer pw(payload);
  pw.put_bytes(f.roots.data(), f.roots.size() * sizeof(std::int32_t));
  pw.put_bytes(f.nodes.data(), f.nodes.size() * sizeof(ForestNode));
  pw.put_bytes(f.leaves.data(), f.leaves.size() * sizeof(ForestLeaf));
  h.payload_checksum = checksum(payload);
  std::vector<std::byte> out;
  Writer w(out);
  write_header(w, h, false);
  h.header_checksum = checksum(out);
  w.put(h.header_checksum);
  out.resize(kHeaderBytes, std::byte{0});
  out.insert(out.end(), payload.begin(), payload.end());
  return out;
}

Forest parse_forest(std::span<const std::byte> bytes, const std::string& name) {
  Reader r(bytes, name);
  char magic[8];
  r.get_bytes(magic, sizeof magic, "magic");
  if (std::memcmp(magic, kMagic, sizeof magic) != 0)
    throw error_at(name,
                   "not a mimic body-part forest (expected magic MIMICRF1; made by `mimic "
                   "train`)");
  Header h;
  h.version = r.get<std::uint32_t>("version");
  if (h.version != kForestFormatVersion)
    throw error_at(name, fmt::format("format version {}, this build reads version {}: train it "
                                     "again with this build's `mimic train`",
                                     h.version, kForestFormatVersion));
  h.byte_order = r.get<std::uint32_t>("byte order");
  if (h.byte_order != kByteOrderMark)
    throw error_at(name, "byte order mark: written by a machine of the other byte order");
  h.trees = r.get<std::uint32_t>("trees");
  h.nodes = r.get<std::uint32_t>("nodes");
  h.leaves = r.get<std::uint32_t>("leaves");
  h.parts = r.get<std::uint32_t>("parts");
  h.votes_per_leaf = r.get<std::uint32_t>("votes per leaf");
  h.joints = r.get<std::uint32_t>("joints");
  h.feature_width = r.get<std::uint32_t>("feature width");
  h.feature_height = r.get<std::uint32_t>("feature height");
  h.feature_background = r.get<std::uint32_t>("feature background");
  h.seed = r.get<std::uint64_t>("seed");
  h.frames = r.get<std::uint32_t>("frames");
  h.samples = r.get<std::uint32_t>("samples");
  h.max_depth = r.get<std::uint32_t>("max depth");
  h.features_per_node = r.get<std::uint32_t>("features per node");
  r.get_bytes(h.description, kDescriptionBytes, "description");
  h.payload_checksum = r.get<std::uint64_t>("payload checksum");
  const std::size_t checked = r.at();
  h.header_checksum = r.get<std::uint64_t>("header checksum");
  if (checksum(bytes.first(checked)) != h.header_checksum)
    throw error_at(name, "header checksum mismatch: the file is damaged");
  const auto expect = [&](std::uint32_t got, std::uint32_t want, const char* field) {
    if (got != want)
      throw error_at(
          name, fmt::format("{} is {}, this build expects {}: train it again", field, got, want));
  };
  expect(h.parts, kBodyParts, "parts");
  expect(h.votes_per_leaf, kVotesPerLeaf, "votes per leaf");
  expect(h.joints, kJointCount, "joints");
  expect(h.feature_width, kFeatureWidth, "feature width");
  expect(h.feature_height, kFeatureHeight, "feature height");
  expect(h.feature_background, kFeatureBackground, "feature background");
  if (h.trees == 0 || h.trees > kMaxTrees || h.nodes == 0 || h.nodes > kMaxNodes || h.leaves == 0 ||
      h.leaves > kMaxLeaves)
    throw error_at(name, fmt::format("implausible counts: {} trees (1 .. {}), {} nodes, {} "
                                     "leaves (1 .. {} each)",
                                     h.trees, kMaxTrees, h.nodes, h.leaves, kMaxNodes));
  const std::size_t payload =
      h.trees * sizeof(std::int32_t) + h.nodes * sizeof(ForestNode) + h.leaves * sizeof(ForestLeaf);
  if (bytes.size() != kHeaderBytes + payload)
    throw error_at(name,
                   fmt::format("{} bytes, expected {} for {} trees, {} nodes and {} leaves",
                               bytes.size(), kHeaderBytes + payload, h.trees, h.nodes, h.leaves));
  const std::span<const std::byte> body = bytes.subspan(kHeaderBytes);
  if (checksum(body) != h.payload_checksum)
    throw error_at(name, "payload checksum mismatch: the file is damaged");
  Forest f;
  f.roots.resize(h.trees);
  f.nodes.resize(h.nodes);
  f.leaves.resize(h.leaves);
  std::memcpy(f.roots.data(), body.data(), h.trees * sizeof(std::int32_t));
  std::memcpy(f.nodes.data(), body.data() + h.trees * sizeof(std::int32_t),
              h.nodes * sizeof(ForestNode));
  std::memcpy(f.leaves.data(),
              body.data() + h.trees * sizeof(std::int32_t) + h.nodes * sizeof(ForestNode),
              h.leaves * sizeof(ForestLeaf));
  // Every index in range and every walk finite: children come after their parent.
  for (std::size_t t = 0; t < f.roots.size(); ++t)
    if (f.roots[t] < 0 || static_cast<std::uint32_t>(f.roots[t]) >= h.nodes)
      throw error_at(name,
                     fmt::format("tree {}: root {} outside the {} nodes", t, f.roots[t], h.nodes));
  for (std::size_t n = 0; n < f.nodes.size(); ++n) {
    const ForestNode& node = f.nodes[n];
    if (node.child < 0) {
      const auto leaf = static_cast<std::int64_t>(-(static_cast<std::int64_t>(node.child) + 1));
      if (leaf >= h.leaves)
        throw error_at(name,
                       fmt::format("node {}: leaf {} outside the {} leaves", n, leaf, h.leaves));
      continue;
    }
    if (static_cast<std::size_t>(node.child) <= n ||
        static_cast<std::size_t>(node.child) + 1 >= f.nodes.size())
      throw error_at(name, fmt::format("node {}: children {} and {} must follow it and lie "
                                       "within the {} nodes",
                                       n, node.child, node.child + 1, h.nodes));
    if (!std::isfinite(node.threshold))
      throw error_at(name, fmt::format("node {}: threshold is not a number", n));
    for (const std::int16_t o :
         {node.feature.ux, node.feature.uy, node.feature.vx, node.feature.vy})
      if (std::abs(static_cast<int>(o)) > kMaxOffset)
        throw error_at(name, fmt::format("node {}: feature offset {} beyond {} pixel metres", n, o,
                                         kMaxOffset));
  }
  for (std::size_t l = 0; l < f.leaves.size(); ++l) {
    const ForestLeaf& leaf = f.leaves[l];
    if (leaf.part >= kBodyParts)
      throw error_at(
          name, fmt::format("leaf {}: part {} (expected 0 .. {})", l, leaf.part, kBodyParts - 1));
    for (const LeafVote& v : leaf.votes)
      if (v.weight != 0 && v.joint >= kJointCount)
        throw error_at(name, fmt::format("leaf {}: a vote for joint {} (expected 0 .. {})", l,
                                         v.joint, kJointCount - 1));
  }
  f.info.seed = h.seed;
  f.info.frames = h.frames;
  f.info.samples = h.samples;
  f.info.max_depth = h.max_depth;
  f.info.features_per_node = h.features_per_node;
  h.description[kDescriptionBytes - 1] = 0;
  f.info.description = h.description;
  return f;
}

void write_forest(const std::filesystem::path& path, const Forest& forest) {
  const std::vector<std::byte> bytes = serialize_forest(forest);
  write_file_atomic(path, bytes);
}

Forest read_forest(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw error_at(path.string(), "no such model file (a body-part forest from `mimic train`)");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size > kMaxFileBytes)
    throw error_at(path.string(),
                   fmt::format("larger than {} MB: not a body-part forest", kMaxFileBytes >> 20));
  const std::string text = read_regular_file(path, input_limit::model);
  return parse_forest(std::as_bytes(std::span(text.data(), text.size())), path.string());
}

std::filesystem::path default_forest_path() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("MIMIC_TRACKING_MODEL"); env && *env) return env;
  std::error_code ec;
  std::vector<fs::path> candidates;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path() / "../share/mimic/tracking/body_parts.forest");
  candidates.push_back(MIMIC_TRACKING_INSTALLED_MODEL);
  candidates.push_back(MIMIC_TRACKING_SOURCE_MODEL);
  std::string tried;
  for (const fs::path& c : candidates) {
    if (fs::is_regular_file(c, ec)) return c.lexically_normal();
    tried += "\n  " + c.lexically_normal().string();
  }
  throw error_at("tracking model",
                 "no body-part forest found (set MIMIC_TRACKING_MODEL or install "
                 "share/mimic/tracking/body_parts.forest); tried:" +
                     tried);
}

}  // namespace mimic::tracking
