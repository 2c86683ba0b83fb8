#pragma once
// What the shipped body-part forest learns from: the training side of the simulator's split
// (firmware/simulate/split.hpp: the pose sampler and 01_01, man.off and human-blend.off, camera
// placements and seeds away from the held-out ones, every kiosk scenario). Its accuracy is
// reported on the held-out side (simulate::held_out_recordings(): 01_03 and Boxing_Toes on
// human.off, the held-out cameras and seeds), which nothing here reads.
#include <vector>

#include "firmware/simulate/split.hpp"

namespace mimic::tracking {

// The first `count` training recordings of the split.
std::vector<simulate::RecordingSpec> forest_training_recordings(int count);

}  // namespace mimic::tracking
