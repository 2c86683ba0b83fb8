#pragma once
// Biovision hierarchy (BVH) motion capture: the skeleton (joints, offsets, channels) and the
// motion (one row of channel values per frame), and the pose at any time.
//
//   offset      the joint's position in its parent's frame at rest (the clip's length unit)
//   channels    which of X/Y/Zposition and X/Y/Zrotation (degrees) the motion rows drive, in order;
//               a joint's local rotation is the product of its rotation channels in that order
//   motion      #frames by #channels (all joints' channels in hierarchy order)
// End sites are joints without channels, named "<parent>_End".
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mimic::simulate {

enum class BvhChannel { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

struct BvhJoint {
  std::string name;
  int parent = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<BvhChannel> channels;
  std::size_t first_channel = 0;  // column of its first channel in `motion`
  bool end_site = false;
};

struct BvhClip {
  std::filesystem::path path;
  std::vector<BvhJoint> joints;  // parents before children
  Eigen::MatrixXd motion;        // #frames by #channels
  double frame_time = 0;         // seconds
  int frame_count() const { return static_cast<int>(motion.rows()); }
  double duration() const { return frame_count() > 0 ? (frame_count() - 1) * frame_time : 0; }
};

// Parses a BVH file; throws mimic::Error "PATH:LINE: what" for anything malformed.
BvhClip read_bvh(const std::filesystem::path& path);
BvhClip parse_bvh(const std::string& text, const std::string& name);

// Global joint frames (rotation + position) at `seconds` into the clip: neighbouring frames are
// blended (local rotations slerped, translations interpolated), so any rate can be sampled; times
// past the end hold the last frame. rest = true ignores the motion (all channels zero).
using JointFrames = std::vector<Eigen::Isometry3d>;
JointFrames bvh_pose(const BvhClip& clip, double seconds);
JointFrames bvh_rest_pose(const BvhClip& clip);

}  // namespace mimic::simulate
