#pragma once
// Where the 20 Kinect SDK v1 joints (core/skeleton.hpp) sit on a BVH skeleton, found by the names
// common to BVH conventions (CMU: LeftArm/LeftForeArm/LeftHand/LeftUpLeg/LeftLeg/LeftFoot;
// Boxing_Toes and other MotionBuilder exports: LeftShoulder/LeftElbow/LeftWrist/LeftHip/LeftKnee/
// LeftAnkle; Mixamo: "mixamorig:LeftArm"...; Biped: "Bip01 L UpperArm"...) and by the structure:
//
//   Kinect joint      BVH source
//   ElbowL/R          the first joint of that side named *forearm*, *elbow* or *lowerarm*
//   ShoulderL/R       the elbow's parent (skipping *twist*/*roll* helpers)
//   WristL/R          the elbow's child named *hand*/*wrist* (else its first child)
//   HandL/R           halfway from the wrist to the mean of its children (knuckles), else the wrist
//   KneeL/R           the first joint of that side named *knee*, *shin*, *calf*, *lowerleg* or
//   *leg* HipL/R            the knee's parent;  AnkleL/R  the knee's child FootL/R           the
//   ankle's child (toe base or end site), else the ankle HipCenter         the nearest common
//   ancestor of the two hips Head              halfway from the joint named *head* to its child
//   (end site), else the head ShoulderCenter    the point of the spine chain (HipCenter .. Head)
//   nearest to the midpoint of
//                     the shoulders at rest
//   Spine             the point of that chain a fifth of its length from HipCenter to
//   ShoulderCenter
// So extra or differently named spine, neck, clavicle and finger joints do no harm. A skeleton
// that lacks an elbow, knee or head on either side is refused with the list of what is missing.
#include <array>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "firmware/core/skeleton.hpp"
#include "firmware/simulate/bvh.hpp"

namespace mimic::simulate {

struct KinectMapping {
  // Each Kinect joint as a weighted sum of BVH joint positions (weights sum to 1).
  std::array<std::vector<std::pair<int, double>>, kJointCount> sources;
  std::array<std::string, kJointCount> description;  // e.g. "LeftForeArm", "0.7 Spine1 + 0.3 Neck"
};

// Throws mimic::Error "CLIP: cannot map ... missing: ..." when a joint cannot be placed.
KinectMapping map_to_kinect(const BvhClip& clip);

using KinectJoints = Eigen::Matrix<double, kJointCount, 3, Eigen::RowMajor>;
// Joint j's position in J.
inline Eigen::Vector3d joint_at(const KinectJoints& J, Joint j) {
  return J.row(index(j)).transpose();
}
// The 20 joints in the clip's own frame and unit for the given joint frames.
KinectJoints kinect_joints(const KinectMapping& mapping, const JointFrames& frames);

}  // namespace mimic::simulate
