#pragma once
// Handle helpers for benchmarks and tests: deterministic handles at a mesh's extremities and a
// scripted path of handle targets after the paper's poses (Fig. 4: a "kung fu" stance, leaning,
// head down). The kiosk itself gets its handles from the character's config; these exist so that
// the solvers can be measured on any mesh without hand-made input.
//
// Shapes:
//   mesh     V #V by 3, F #F by 3
//   targets  m by 3 handle-centroid targets (m handles)
#include <string>
#include <vector>

#include <Eigen/Core>

#include "firmware/deform/solver.hpp"
#include "firmware/geometry/mesh.hpp"

namespace mimic::deform {

// `count` handles at the mesh's extremities: the farthest-point samples, each handle the vertices
// within `radius` (relative to the bbox diagonal) geodesically of its sample. Deterministic.
std::vector<Handle> extremity_handles(const geometry::TriMesh& mesh, int count,
                                      double radius = 0.03);

struct ScriptedPose {
  std::string name;
  Targets targets;  // m by 3
};

// The three key poses for `handles` on `mesh`, no handle moving more than 30 % of the bbox
// diagonal. Axes come from the bbox: a1 the longest extent (up for a standing character), a2 the
// second (sideways), a3 the shortest (front-back), so poses are defined on any mesh:
//   kung_fu    the first extremity thrusts 0.30 d along a3, the second swings out 0.15 d along a2
//              and up 0.10 d along a1 (a punch and a kick);
//   lean       the handles above the centroid (along a1) turn about the a3 axis through the
//              centroid until the farthest moves 0.25 d, those below stay (feet planted);
//   head_down  the topmost handle goes down 0.20 d along a1 and forward 0.15 d along a3.
std::vector<ScriptedPose> scripted_poses(const geometry::TriMesh& mesh,
                                         const std::vector<Handle>& handles);

// The scripted path through the key poses: frames evenly spaced over rest -> poses[0] -> ... ->
// poses.back() -> rest with smoothstep easing. Returns the frame's targets and, when the frame
// lands on a key pose, its index in `pose_index` (else -1). frames >= 2 * poses.size() + 2 puts
// every key pose on a frame.
Targets scripted_targets(const Targets& rest_targets, const std::vector<ScriptedPose>& poses,
                         int frame, int frames, int* pose_index = nullptr);

}  // namespace mimic::deform
