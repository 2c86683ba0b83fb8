#pragma once
// Whom to follow. A followed user is matched each frame to the segmented person standing nearest
// to where they stood (on the floor), within a reach that grows while they are not seen; so a
// passer-by in front of or behind them, standing elsewhere on the floor, neither takes their place
// nor ends their track. A user unseen for more than hold_frames, or who walked out of the play
// area, is let go. With nobody followed, the person nearest the middle of the play area (among
// those inside it) is followed once seen confirm_frames in a row, under a new id.
#include <cstdint>

#include <Eigen/Core>

#include "firmware/tracking/segmentation.hpp"
#include "firmware/tracking/tracker.hpp"

namespace mimic::tracking {

struct UserChoiceOptions {
  PlayArea area;
  int hold_frames = 45;
  int confirm_frames = 2;
  double match_mm = 450;        // how far a user may move between two frames (floor)
  double reach_growth_mm = 60;  // per frame unseen, up to max_reach_mm
  double max_reach_mm = 900;
  double enter_margin_mm = 250;  // the play area, widened by this, admits a new user
  double leave_margin_mm = 500;  // a user further out than this is let go
};

struct UserChoice {
  std::uint32_t user_id = 0;  // 0: nobody followed
  std::uint32_t last_id = 0;  // ids handed out so far
  int person = -1;            // the user's person in this frame's segmentation, -1: not seen
  bool new_user = false;      // the user started being followed in this frame
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // where the user stands (floor frame, mm)
  int missing = 0;                                     // frames in a row not seen
  // A newcomer being confirmed.
  Eigen::Vector3d candidate = Eigen::Vector3d::Zero();
  int candidate_frames = 0;
};

// Where a person stands on the floor: their surface's centre, a body's half depth behind it.
Eigen::Vector3d standing_position(const PersonBlob& person);

// One frame of the choice; `people` from this frame's segmentation (positions in the floor frame).
void choose_user(UserChoice& choice, const Segmentation& people, const UserChoiceOptions& options);

// Forgets the followed user (ids keep counting).
void drop_user(UserChoice& choice);

}  // namespace mimic::tracking
