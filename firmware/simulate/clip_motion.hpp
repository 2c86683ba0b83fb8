#pragma once
// A BVH clip as one person's motion, in the person's own frame (pose_model.hpp's "local": mm,
// y up, floor y = 0, facing +z at the clip's first frame, left +x), scaled to their body (the
// clip's and the rig's head-to-ankle spans at rest) with its feet on the floor where the rig's
// are. The clip's travel over the floor is taken out (the 2 s moving average of its hips), so the
// person moves only where their path (scene.hpp) takes them, keeping the sway and steps of the
// second either side; turns stay in. So is what the performer climbs onto (the feet's lowest
// point within a quarter second either side, eased, is the floor), while jumps leave it.
//
// Variety from one clip: mirrored (left and right swapped: the mirror image of the performance,
// what a left-handed performer might have done), and time-warped (played faster or slower, the
// speed varying smoothly by `warp` over kWarpPeriod, from any start). Past either end the clip
// plays on backwards (ping-pong), so a short clip fills a long scene without jumping.
#include <memory>

#include "firmware/simulate/bvh.hpp"
#include "firmware/simulate/kinect_mapping.hpp"
#include "firmware/simulate/pose_model.hpp"

namespace mimic::simulate {

inline constexpr double kWarpPeriod = 4.0;  // seconds

struct ClipOptions {
  bool mirror = false;
  double speed = 1.0;    // 0.25 .. 4: the clip's seconds per scene second
  double warp = 0.0;     // 0 .. 0.9: the speed swings between (1 - warp) and (1 + warp) times it
  double start_s = 0.0;  // where in the clip the scene's time 0 falls
};

class ClipMotion {
 public:
  // Throws mimic::Error naming the clip when it cannot be mapped to the Kinect joints, and naming
  // the option (--speed, --warp, --clip-start) when one is out of range.
  ClipMotion(std::shared_ptr<const BvhClip> clip, const BodyMeasures& body,
             const ClipOptions& options);
  // The clip's own time at scene time `seconds` (warped, then folded into the clip).
  double clip_time(double seconds) const;
  // The 20 joints at scene time `seconds`, local frame.
  KinectJoints at(double seconds) const;
  const KinectMapping& mapping() const { return mapping_; }
  const BvhClip& clip() const { return *clip_; }

 private:
  KinectJoints placed(double clip_seconds) const;  // local frame, travel not yet taken out

  std::shared_ptr<const BvhClip> clip_;
  ClipOptions options_;
  KinectMapping mapping_;
  double scale_ = 1;
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation_ = Eigen::Vector3d::Zero();
  // What is taken out, at 30 Hz of the clip's time: x, z the hips' moving average over the floor,
  // y the ground the feet stand on above the floor.
  std::vector<Eigen::Vector3d> drift_;
};

}  // namespace mimic::simulate
