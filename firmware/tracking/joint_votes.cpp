#include "firmware/tracking/joint_votes.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace mimic::tracking {
namespace {

using Index = std::size_t;
constexpr Index kMaxVotes = 8192;

// Mean shift from `seed` over the votes (Epanechnikov kernel of radius h); returns the mode.
Eigen::Vector3f mean_shift(const std::vector<Vote>& votes, Eigen::Vector3f seed, float h,
                           int iterations) {
  const float h2 = h * h;
  for (int it = 0; it < iterations; ++it) {
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    float total = 0;
    for (const Vote& v : votes) {
      const float d2 = (v.position - seed).squaredNorm();
      if (d2 >= h2) continue;
      const float k = v.weight * (1 - d2 / h2);
      sum += k * v.position;
      total += k;
    }
    if (total <= 0) break;
    const Eigen::Vector3f next = sum / total;
    const float moved = (next - seed).squaredNorm();
    seed = next;
    if (moved < 4) break;  // 2 mm
  }
  return seed;
}

// The share of the votes' weight within h of p (kernel-weighted).
float support(const std::vector<Vote>& votes, const Eigen::Vector3f& p, float h) {
  const float h2 = h * h;
  float at = 0;
  for (const Vote& v : votes) {
    const float d2 = (v.position - p).squaredNorm();
    if (d2 < h2) at += v.weight * (1 - d2 / h2);
  }
  return at;
}

// The two densest 100 mm voxels of the votes (their weighted centroids), the second at least
// 300 mm from the first; count: how many were found.
int densest_voxels(const std::vector<Vote>& votes, VoxelHash& h,
                   std::array<Eigen::Vector3f, 2>& out) {
  for (const int slot : h.used) h.key[static_cast<Index>(slot)] = 0;
  h.used.clear();
  for (const Vote& v : votes) {
    const auto cell = [](float c) {
      return static_cast<std::uint32_t>(
          std::clamp(static_cast<int>(std::floor(c / 100)) + 512, 0, 1023));
    };
    const std::uint32_t key =
        1u + (cell(v.position.x()) | cell(v.position.y()) << 10 | cell(v.position.z()) << 20);
    std::uint32_t slot = (key * 2654435761u) >> 20;  // 12 bits
    for (int probe = 0; probe < VoxelHash::kSlots; ++probe) {
      const auto i = static_cast<Index>(slot);
      if (h.key[i] == key) {
        h.weight[i] += v.weight;
        h.sum[i] += v.weight * v.position;
        break;
      }
      if (h.key[i] == 0) {
        if (h.used.size() >= VoxelHash::kSlots / 2) break;  // full enough: drop the vote
        h.key[i] = key;
        h.weight[i] = v.weight;
        h.sum[i] = v.weight * v.position;
        h.used.push_back(static_cast<int>(slot));
        break;
      }
      slot = (slot + 1) & (VoxelHash::kSlots - 1);
    }
  }
  int best = -1;
  for (const int slot : h.used)
    if (best < 0 || h.weight[static_cast<Index>(slot)] > h.weight[static_cast<Index>(best)])
      best = slot;
  if (best < 0) return 0;
  out[0] = h.sum[static_cast<Index>(best)] / h.weight[static_cast<Index>(best)];
  int second = -1;
  for (const int slot : h.used) {
    const auto i = static_cast<Index>(slot);
    if ((h.sum[i] / h.weight[i] - out[0]).norm() < 300) continue;
    if (second < 0 || h.weight[i] > h.weight[static_cast<Index>(second)]) second = slot;
  }
  if (second < 0) return 1;
  out[1] = h.sum[static_cast<Index>(second)] / h.weight[static_cast<Index>(second)];
  return 2;
}

}  // namespace

void make_vote_scratch(VoteScratch& s) {
  for (auto& v : s.votes) {
    v.clear();
    v.reserve(kMaxVotes);
  }
  s.part.clear();
  s.part.reserve(kGridCells);
  s.voxels.key.fill(0);
  s.voxels.used.clear();
  s.voxels.used.reserve(VoxelHash::kSlots);
}

void forest_candidates(const Forest& forest, const FeatureImage& image, const UserPoints& user,
                       const capture::Intrinsics& K, const VoteOptions& o,
                       const Eigen::Matrix<double, kJointCount, 3, Eigen::RowMajor>* previous,
                       VoteScratch& s, JointCandidates& out) {
  for (auto& v : s.votes) v.clear();
  s.part.assign(user.size(), static_cast<std::uint8_t>(kNotBody));
  out = JointCandidates{};
  const Index n = user.size();
  if (n == 0) return;
  // Thin a near user (many cells) to max_cells, evenly over the grid.
  const Index stride =
      n > static_cast<Index>(o.max_cells)
          ? (n + static_cast<Index>(o.max_cells) - 1) / static_cast<Index>(o.max_cells)
          : 1;
  const capture::Intrinsics Kf = feature_intrinsics(K);
  const int trees = forest.tree_count();
  const float per_tree = 1.0f / static_cast<float>(trees);
  for (Index i = 0; i < n; i += stride) {
    const std::int32_t cell = user.cell[i];
    const int x = (cell % kGridWidth) * (kGridStep / kFeatureScale);
    const int y = (cell / kGridWidth) * (kGridStep / kFeatureScale);
    const std::uint16_t d = image.at(x, y);
    if (d == kFeatureBackground) continue;
    const Eigen::Vector3f p = capture::back_project(Kf, x, y, d).cast<float>();
    const float area = 1e-6f * static_cast<float>(d) * static_cast<float>(d) * per_tree *
                       static_cast<float>(stride);
    std::array<float, kBodyParts> part_votes{};
    for (int t = 0; t < trees; ++t) {
      const ForestLeaf& leaf = forest_leaf(forest, t, image, x, y, d);
      part_votes[leaf.part] += leaf.part_share;
      for (const LeafVote& v : leaf.votes) {
        if (v.weight == 0) break;
        std::vector<Vote>& votes = s.votes[v.joint];
        if (votes.size() >= kMaxVotes) continue;
        const Eigen::Vector3f offset(v.offset[0], v.offset[1], v.offset[2]);
        votes.push_back({p + offset, area * static_cast<float>(v.weight) * (1.0f / 255)});
      }
    }
    s.part[i] = static_cast<std::uint8_t>(std::max_element(part_votes.begin(), part_votes.end()) -
                                          part_votes.begin());
  }
  for (Index j = 0; j < static_cast<Index>(kJointCount); ++j) {
    const std::vector<Vote>& votes = s.votes[j];
    if (votes.empty()) continue;
    float total = 0;
    for (const Vote& v : votes) total += v.weight;
    out.weight[j] = total;
    if (!(total > 0)) continue;
    // Seeds: where the joint was, and where its votes are densest.
    std::array<Eigen::Vector3f, 2> dense;
    const int n_dense = densest_voxels(votes, s.voxels, dense);
    std::array<std::pair<Eigen::Vector3f, float>, 3> found;
    int seeds = 0;
    const auto add = [&](const Eigen::Vector3f& seed) {
      Eigen::Vector3f m = mean_shift(votes, seed, 2 * o.bandwidth_mm, 3);
      m = mean_shift(votes, m, o.bandwidth_mm, o.iterations);
      found[static_cast<Index>(seeds++)] = {m, support(votes, m, o.bandwidth_mm)};
    };
    if (previous) add(previous->row(static_cast<Eigen::Index>(j)).transpose().cast<float>());
    for (int k = 0; k < n_dense; ++k) add(dense[static_cast<Index>(k)]);
    // Strongest first (three at most: an insertion sort).
    for (int a = 1; a < seeds; ++a)
      for (int b = a;
           b > 0 && found[static_cast<Index>(b)].second > found[static_cast<Index>(b - 1)].second;
           --b)
        std::swap(found[static_cast<Index>(b)], found[static_cast<Index>(b - 1)]);
    int count = 0;
    for (int k = 0; k < seeds && count < kModesPerJoint; ++k) {
      const auto& [mode, support] = found[static_cast<Index>(k)];
      if (!(support > 0)) continue;
      if (count == 1 && (mode - out.modes[j][0].position.cast<float>()).norm() < o.bandwidth_mm)
        continue;  // the same mode twice
      out.modes[j][static_cast<Index>(count)] = {mode.cast<double>(), support / total};
      ++count;
    }
    out.count[j] = count;
  }
}

}  // namespace mimic::tracking
