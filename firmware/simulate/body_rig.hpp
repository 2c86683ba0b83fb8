#pragma once
// A human body surface rigged with the 20 Kinect joints, for the simulator: the mesh is brought
// to a canonical frame (millimetres, y up, feet on y = 0, facing +z, its left on +x), scaled to a
// height and a girth, the joints are placed inside it from landmarks (extremities, anthropometric
// heights after Drillis & Contini, each arm along the surface path from its fingertip, the
// farthest point of that side below the shoulders, at the arm's own measured length in human
// proportions; the head joint in the middle of the head), and every vertex gets automatic
// weights: the two nearest bones it can see (distance to the bone segment, smooth (d1/d2)^8
// falloff; a bone beyond the vertex's own surface, or whose range of surface distance from the
// pelvis does not include the vertex's, is skipped, so neither the chest nor the hip follows the
// hand beside it), then smoothed along the surface so the skin does not tear where neighbours
// chose different bones, keeping the kInfluences largest. A body made of parts (eyes, teeth) is
// joined where its parts come closest, so surface distances reach them.
//
// The landmarks fit people standing with their arms apart (an A or I pose); what they cannot
// place is refused with an Error rather than rigged wrongly: an arm found running to the other
// side or folding back, no two legs at knee height (homer.off, a cartoon whose belly is wider than
// his shoulders, and mannequin-devil.off, a head, are refused).
//
//   V        #V by 3 rest positions, canonical frame, mm
//   F        #F by 3 triangles
//   joints   20 by 3 rest joint positions (core/skeleton.hpp order), mm
//   bone     #V by kInfluences bone of each weight: bone b is the segment from kJointParent[b] to
//            b (b >= 1)
//   weight   #V by kInfluences weights (sum 1; unused slots 0)
#include <array>
#include <cstdint>
#include <vector>

#include "firmware/geometry/mesh.hpp"
#include "firmware/simulate/kinect_mapping.hpp"

namespace mimic::simulate {

inline constexpr int kInfluences = 4;  // bones weighting each vertex

struct BodyRig {
  geometry::Vertices V;
  geometry::Faces F;
  KinectJoints joints = KinectJoints::Zero();
  std::vector<std::array<std::uint8_t, kInfluences>> bone;
  std::vector<std::array<float, kInfluences>> weight;
};

struct BodyOptions {
  double height_mm = 1750;  // 1200 .. 2000
  double girth = 1.0;       // 0.8 .. 1.2: scales the body's thickness around its bones
};

// Throws mimic::Error when the mesh is not plausibly a standing human (empty, degenerate, or what
// the landmarks cannot place, above).
BodyRig rig_body(const geometry::TriMesh& mesh, const BodyOptions& options);

// Bone rotations that carry the rig's rest pose onto `targets` (20 joint positions, mm): the
// pelvis and chest follow the hips' and shoulders' lines, each limb bone swings from its parent's
// frame onto the target direction. Returns the posed joints (the rig's bone lengths, the targets'
// directions, HipCenter at the target's) and the 20 bone rotations (index 0 = pelvis).
struct RigPose {
  KinectJoints joints;
  std::array<Eigen::Matrix3d, kJointCount> rotation;
};
RigPose pose_rig(const BodyRig& rig, const KinectJoints& targets);

// Linear blend skinning of the rig's rest vertices by a pose: out #V by 3.
void skin(const BodyRig& rig, const RigPose& pose, geometry::Vertices& out);

}  // namespace mimic::simulate
