#include "firmware/tracking/training_plan.hpp"

#include "firmware/core/error.hpp"

namespace mimic::tracking {

std::vector<simulate::RecordingSpec> forest_training_recordings(int count) {
  std::vector<simulate::RecordingSpec> out = simulate::training_recordings(count);
  // The split draws its training side so that it never meets the held-out side; checked here
  // too, since a model trained on a held-out clip, body, camera or seed would report nothing.
  for (const simulate::RecordingSpec& r : out)
    if (simulate::held_out_clip(r.clip) || simulate::held_out_body(r.body) ||
        simulate::held_out_body(r.passer_body) || simulate::held_out_camera(r.camera) ||
        simulate::held_out_seed(r.seed))
      throw error_at(r.name,
                     "a training recording of the split uses a held-out clip, body, "
                     "camera or seed");
  return out;
}

}  // namespace mimic::tracking
