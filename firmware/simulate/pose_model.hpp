#pragma once
// Poses made without motion capture: a rig's 20 joints placed from a few targets (where the
// pelvis is and how it, the chest and the head are turned; where each wrist and ankle should be
// and which way its elbow or knee points), by two-bone inverse kinematics that keeps the rig's
// bone lengths and the joints' human ranges (elbow and knee flexion at most 150 and 145 degrees,
// no limb longer than itself). The pose sampler (pose_sampler.hpp) and the walk below build on it.
//
// All of it is in the person's own frame, "local": mm, y up, the floor at y = 0, facing +z, the
// person's left +x, the pelvis above the origin when standing (the rig's canonical frame,
// body_rig.hpp, moved so).
//
//   rest      20 by 3 the rig's rest joints moved into the local frame
//   targets   PoseTargets (wrists, ankles, poles in the local frame)
//   joints    20 by 3 out, local frame
#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "firmware/simulate/body_rig.hpp"
#include "firmware/simulate/kinect_mapping.hpp"

namespace mimic::simulate {

// What the pose model needs to know of a body, measured once from its rig.
struct BodyMeasures {
  // A standing rest skeleton, pelvis above the origin: the rig's heights and torso, made
  // symmetric and square (no turned pelvis or stride of the mesh's own rest pose), limbs straight.
  KinectJoints rest = KinectJoints::Zero();
  double height = 0;                               // mm
  double upper_arm = 0, forearm = 0, hand = 0;     // shoulder-elbow, elbow-wrist, wrist-hand (mm)
  double thigh = 0, shin = 0;                      // hip-knee, knee-ankle
  Eigen::Vector3d foot = Eigen::Vector3d::Zero();  // ankle -> foot, straight ahead
  // How far the body's surface lies in front of the Spine-ShoulderCenter line (mm, local +z) at
  // mid-chest and at the navel.
  double chest_front = 0, belly_front = 0;
  double shoulder_half_width = 0;
};
BodyMeasures measure_body(const BodyRig& rig);

// Index 0 the left side, 1 the right (the person's).
struct PoseTargets {
  Eigen::Vector3d pelvis = Eigen::Vector3d::Zero();  // HipCenter, local frame
  // Rotations (about local axes: x the person's left, y up, z forward) of the pelvis, of the chest
  // relative to the pelvis (bending forward is about +x) and of the head relative to the chest.
  Eigen::Matrix3d pelvis_rotation = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d spine_rotation = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d head_rotation = Eigen::Matrix3d::Identity();
  std::array<Eigen::Vector3d, 2> wrist{}, elbow_pole{};  // pole: where the elbow points
  std::array<Eigen::Vector3d, 2> ankle{}, knee_pole{};
  std::array<double, 2> wrist_bend{};  // hand bent from the forearm's line, radians (palm side)
  std::array<double, 2> foot_yaw{};    // the foot turned out (radians, about y)
};

// The standing rest of a body: arms hanging at the sides, feet under the hips, facing +z.
PoseTargets standing_targets(const BodyMeasures& body);

// The joints for the targets. Unreachable targets are approached along their direction (a wrist
// too far away ends at arm's length, one too near where the elbow's 150 degrees allow).
KinectJoints pose_joints(const BodyMeasures& body, const PoseTargets& targets);

// Lowers the pelvis until both legs reach their ankle targets with the knees a little bent (at
// most `extension` of the leg's length from hip to ankle), as a body stands on its feet.
void settle_pelvis(const BodyMeasures& body, PoseTargets& targets, double extension = 0.985);

// Linear blend of two target sets (rotations slerped), s in 0 .. 1.
PoseTargets blend_targets(const PoseTargets& a, const PoseTargets& b, double s);

// A walk cycle at `phase` (cycles, any real; one cycle is two steps) of a body walking forward
// (+z) in place: the stance foot slides back under the pelvis, the swing foot lifts and moves
// forward, the arms swing against the legs, the pelvis bobs and turns a little.
PoseTargets walk_targets(const BodyMeasures& body, double phase);
// One cycle's length over the floor (mm): what the phase advances by per distance walked.
double stride_length(const BodyMeasures& body);

// Rotation about a local axis by `radians`.
Eigen::Matrix3d rotation(const Eigen::Vector3d& axis, double radians);

}  // namespace mimic::simulate
