#pragma once
// Joint proposals from the user's shape alone (no training): geodesic extremities after Baak et
// al. 2011 and Skeltrack. Over the user's cells joined to their depth-continuous neighbours, the
// surface distance from the torso; the farthest cell is an extremity, which then becomes a source
// too, and so on for up to five: head, hands, feet by their height and side. Along the shortest
// path from each extremity back to the torso the limb's joints sit at the bone lengths of the body
// model; the torso's joints come from the body's axis at the model's heights.
//
// It breaks where geodesics break: a hand on the torso or arms crossed are not extremities. A
// hand held in front of the torso (its forearm nearer than the torso by more than the graph's
// depth step, so no path reaches it) takes the unreached cell in front farthest from its shoulder;
// its wrist and elbow get no proposal and the body model holds them as inferred.
#include <cstdint>
#include <vector>

#include "firmware/tracking/body_model.hpp"
#include "firmware/tracking/joint_proposals.hpp"
#include "firmware/tracking/user_points.hpp"

namespace mimic::tracking {

struct ExtremityScratch {
  std::vector<float> distance;         // per user point: surface distance from the torso
  std::vector<float> nearest;          // per user point: distance from the torso or any extremity
  std::vector<std::int32_t> previous;  // per user point: predecessor towards the torso
  std::vector<std::pair<float, std::int32_t>> heap;
};

void make_extremity_scratch(ExtremityScratch& s);

// Proposals for the user's joints (out: confidence 0 where there is none).
void extremity_proposals(const UserPoints& user, const BodyModel& model, ExtremityScratch& scratch,
                         JointProposals& out);

}  // namespace mimic::tracking
