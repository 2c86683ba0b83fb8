#pragma once
// The body-part forest: a small randomized decision forest over the depth features of
// depth_features.hpp (Shotton et al. 2011), trained by `mimic train` from the simulator. A pixel
// of the user walks each tree to a leaf (left when f(x; u, v) < threshold); a leaf holds the body
// part its training pixels mostly were and, after Girshick et al. 2011, up to kVotesPerLeaf votes:
// for a joint, the offset from the pixel's point to that joint (camera axes, mm) that its training
// pixels agreed on, and how many of them did (the weight).
//
// The model file ("MIMICRF1", little-endian), checked like the character cache:
//   header (256 bytes)  magic, format version, byte-order mark, counts, the feature image's size
//                       and background, the training's parameters and description, the payload's
//                       checksum (XXH3-64) and the header's own
//   roots   i32 x trees          first node of each tree
//   nodes   ForestNode x nodes   16 bytes each; children follow their parent
//   leaves  ForestLeaf x leaves  40 bytes each
// read_forest refuses a file whose sizes, checksums, indices or values are wrong, naming the file
// and the field.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "firmware/core/skeleton.hpp"
#include "firmware/tracking/depth_features.hpp"

namespace mimic::tracking {

inline constexpr std::uint32_t kForestFormatVersion = 1;
inline constexpr int kBodyParts = kJointCount + 1;  // the region of each joint, and "not body"
inline constexpr int kNotBody = kJointCount;
inline constexpr int kVotesPerLeaf = 4;

struct ForestNode {
  DepthFeature feature;
  float threshold = 0;
  std::int32_t child = -1;  // >= 0: the left child (the right is child + 1); < 0: leaf -(child + 1)
};
static_assert(sizeof(ForestNode) == 16);

struct LeafVote {
  std::uint8_t joint = 0;   // core/skeleton.hpp's order
  std::uint8_t weight = 0;  // 0..255: the share of the leaf's pixels agreeing; 0 = no vote
  std::array<std::int16_t, 3> offset{};  // mm, from the pixel's point to the joint
};
static_assert(sizeof(LeafVote) == 8);

struct ForestLeaf {
  std::array<LeafVote, kVotesPerLeaf> votes{};  // strongest first
  std::uint8_t part = kNotBody;                 // the most frequent part
  std::uint8_t part_share = 0;                  // its share, 0..255
  std::array<std::uint8_t, 6> reserved{};
};
static_assert(sizeof(ForestLeaf) == 40);

// What the model says about how it was made (stored in the header).
struct ForestInfo {
  std::uint64_t seed = 0;
  std::uint32_t frames = 0;   // training frames
  std::uint32_t samples = 0;  // training pixels per tree
  std::uint32_t max_depth = 0;
  std::uint32_t features_per_node = 0;
  std::string description;  // at most 95 characters
};

struct Forest {
  std::vector<std::int32_t> roots;
  std::vector<ForestNode> nodes;
  std::vector<ForestLeaf> leaves;
  ForestInfo info;
  int tree_count() const { return static_cast<int>(roots.size()); }
};

// The leaf pixel (x, y) of depth d (mm, a user pixel of `image`) reaches in tree t.
template <typename Image>
inline const ForestLeaf& forest_leaf(const Forest& forest, int t, const Image& image, int x, int y,
                                     std::uint16_t d) {
  const float inv_m = 1000.0f / static_cast<float>(d);
  std::int32_t n = forest.roots[static_cast<std::size_t>(t)];
  for (;;) {
    const ForestNode& node = forest.nodes[static_cast<std::size_t>(n)];
    if (node.child < 0) return forest.leaves[static_cast<std::size_t>(-(node.child + 1))];
    n = node.child +
        (feature_response(image, x, y, d, inv_m, node.feature) < node.threshold ? 0 : 1);
  }
}

// The file's bytes and back; parse_forest/read_forest throw mimic::Error naming `name` (the path)
// and what is wrong.
std::vector<std::byte> serialize_forest(const Forest& forest);
Forest parse_forest(std::span<const std::byte> bytes, const std::string& name);
void write_forest(const std::filesystem::path& path, const Forest& forest);  // atomic
Forest read_forest(const std::filesystem::path& path);

// The model the tracker loads when TrackerOptions::model is "": $MIMIC_TRACKING_MODEL, else the
// installed <prefix>/share/mimic/tracking/body_parts.forest beside the program, else the source
// tree's configs/tracking/body_parts.forest. Throws naming what it tried.
std::filesystem::path default_forest_path();

}  // namespace mimic::tracking
