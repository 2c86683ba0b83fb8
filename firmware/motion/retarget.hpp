#pragma once
// Motion retargeting (paper §3.2 Eq. 5 and §3.3 Eq. 6-7): filtered joint positions become
// handle targets C <- C + H, H = M S.
//
// Per frame, for each joint k (filtered positions f(p), mm, camera space; ref the preset's
// reference joint, or 0 when it has none):
//   d_k = (f(p_k^t) - f(p_ref^t)) - (f(p_k^t-1) - f(p_ref^t-1))             Eq. 6
// Each mapped handle i (row i of M, Eq. 7) takes the MEAN of its joints' movements (the row of M
// holds 1/n for each of its n joints: a tail driven by both hands moves by their average, so a
// handle never moves further than its joints do), masked and scaled per camera axis (the panel's
// checkboxes and scales), then carried into model space:
//   H_i = A_i (mask_i .* scale_i .* sum_k M_ik d_k),
//   A_i = gain R^T F P                                                      (3 by 3)
// P: camera -> view (the display: x right, y up, z towards the viewer). The camera's x points to
//    the sensor's left, which is the visitor's right, so a mirror is P = diag(1, 1, -1) (the
//    visitor's sideways moves keep their screen direction, moving towards the screen comes out
//    of it) with each joint replaced by its mirror partner (the visitor's left hand drives what
//    the preset names right); without mirror, P = diag(-1, 1, -1): the character moves as the
//    visitor would if turned round to face them.
// F: form scaling, Eq. 5 in differences (its offset r/2 cancels): diag(w_x/u, w_y/u, w_z/u) with
//    w the character's rest bounding box measured along the view axes (model units; w_z the mean
//    of w_x and w_y as in the paper) and u the visitor's height in mm (arm span ~ height).
// R: the character's display rotation (model -> view); R^T brings view moves into the model.
// Targets: C_i = rest_i + O_i, O_i <- O_i + H_i (the offsets accumulate unclamped, so leaving
// the safety box and coming back loses nothing), then C clamped to the box: the rest bounding box
// grown by box_margin times its diagonal. Anchors stay at rest. When the user is lost the offsets
// ease to zero over rest_seconds (smoothstep): the character returns to its rest pose.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "firmware/config/config.hpp"
#include "firmware/motion/joint_filter.hpp"

namespace mimic::motion {

using Targets = Eigen::Matrix<double, Eigen::Dynamic, 3>;  // m by 3, model coordinates

// What retarget_step needs, computed once per character and preset.
struct RetargetSetup {
  // The solver's handles, in character order: every handle the preset maps, and every anchor
  // of the character or the preset (character.handles indices). Handles neither mapped nor
  // anchored are left free: the solver does not constrain them.
  std::vector<int> handles;
  std::vector<bool> anchor;  // per solver handle
  Targets rest;              // m by 3 rest centroids
  // Row i of M (Eq. 7) as (joint, weight) pairs, joints already mirrored when the preset is.
  std::vector<std::vector<std::pair<int, double>>> rows;
  std::vector<Eigen::Vector3d> mask_scale;  // per handle: mask .* scale (camera axes)
  std::vector<Eigen::Matrix3d> to_model;    // per handle: A_i without the 1/u of F
  Eigen::Matrix3d camera_to_view = Eigen::Matrix3d::Identity();  // P
  Eigen::Vector3d view_extent = Eigen::Vector3d::Ones();         // w (model units)
  std::optional<int> reference;                                  // joint index
  Eigen::RowVector3d box_min, box_max;                           // model units
  double rest_seconds = 1.0;
};

// rest_centroids: #handles by 3, the rest centroid of every handle of `character` (in its
// order); rest_min/rest_max: the rest mesh's bounding box (model units).
RetargetSetup retarget_precompute(const config::Character& character, const config::Preset& preset,
                                  const Targets& rest_centroids, const Eigen::RowVector3d& rest_min,
                                  const Eigen::RowVector3d& rest_max);

struct RetargetState {
  Targets offset;   // m by 3 accumulated H (model units), unclamped
  Targets targets;  // m by 3 the clamped targets of the last step
  Eigen::Matrix<double, kJointCount, 3, Eigen::RowMajor> previous;  // relative positions, t-1
  bool have_previous = false;
  bool user = false;             // a user is being followed
  double lost_for = 0;           // seconds since the user was lost
  Targets offset_at_loss;        // where the ease to rest starts
  double visitor_height = 1700;  // u (mm): estimated from the skeleton's bone lengths
  int height_samples = 0;
};

RetargetState make_retarget_state(const RetargetSetup& setup);

// Back to rest at once (offsets 0, targets at rest, no user, the default height), in place:
// allocates nothing.
void reset(const RetargetSetup& setup, RetargetState& state);

// The visitor's height (mm) from bone lengths, which do not change when they crouch or reach:
// Head..HipCenter along the spine, plus the mean leg (Hip..Ankle), plus 150 mm for the crown,
// the pelvis and the foot. nullopt when those joints are not all valid.
std::optional<double> visitor_height_mm(const JointPositions& joints, const SkeletonFilter& filter);

// One frame: filter.joints says which joints are valid, `joints` is the filter's output, `user`
// whether a skeleton is tracked at all, dt the seconds since the last step. Writes state.targets.
void retarget_step(const RetargetSetup& setup, RetargetState& state, const JointPositions& joints,
                   const SkeletonFilter& filter, bool user, double dt);

}  // namespace mimic::motion
