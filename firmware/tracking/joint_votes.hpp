#pragma once
// Joint proposals from the body-part forest (forest.hpp), after Girshick et al. 2011: every
// classified pixel of the user casts its leaves' votes (its point plus the leaf's offset to a
// joint, weighted by the leaf's agreement and by the pixel's area, z^2, so near and far bodies
// count alike); per joint, mean shift (Epanechnikov kernel, bandwidth_mm) from the previous
// frame's joint and from the two densest 100 mm voxels of votes finds up to two modes. A mode's
// confidence is the share of the joint's vote weight it gathers: a visible joint's votes agree, an
// occluded one's scatter.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "firmware/tracking/depth_features.hpp"
#include "firmware/tracking/forest.hpp"
#include "firmware/tracking/joint_proposals.hpp"
#include "firmware/tracking/user_points.hpp"

namespace mimic::tracking {

struct VoteOptions {
  float bandwidth_mm = 80;
  int iterations = 8;
  int max_cells = 2600;  // classified cells at most (a near user is thinned to this)
};

struct Vote {
  Eigen::Vector3f position;
  float weight;
};

// A small hash of 100 mm voxels: where the votes are densest (the mean shift's seeds).
struct VoxelHash {
  static constexpr int kSlots = 4096;
  std::array<std::uint32_t, kSlots> key{};  // 0: empty
  std::array<float, kSlots> weight{};
  std::array<Eigen::Vector3f, kSlots> sum{};
  std::vector<int> used;
};

struct VoteScratch {
  std::array<std::vector<Vote>, kJointCount> votes;
  VoxelHash voxels;
  std::vector<std::uint8_t> part;  // per user point: its body part (kNotBody where unclassified)
};

void make_vote_scratch(VoteScratch& s);

// Classifies the user's cells and finds the joints' modes. `previous`: last frame's joints (mm),
// or nullptr for a new user. scratch.part holds each user point's part afterwards.
void forest_candidates(const Forest& forest, const FeatureImage& image, const UserPoints& user,
                       const capture::Intrinsics& K, const VoteOptions& options,
                       const Eigen::Matrix<double, kJointCount, 3, Eigen::RowMajor>* previous,
                       VoteScratch& scratch, JointCandidates& out);

}  // namespace mimic::tracking
