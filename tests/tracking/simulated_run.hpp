#pragma once
// One simulated recording of the split (simulate/split.hpp) tracked frame by frame as the daemon
// would, with its truth: what the held-out accuracy test and the training-side error
// decomposition both measure.
#include <cstdint>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "firmware/simulate/kinect_simulator.hpp"
#include "firmware/simulate/split.hpp"
#include "firmware/tracking/track_metrics.hpp"
#include "firmware/tracking/tracker.hpp"

namespace mimic::tracking::test {

struct SimulatedRun {
  std::string name;
  std::vector<FrameRecord> records;
  std::vector<TruthFrame> truth;
  TrackReport report;
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();  // camera axes, from the accelerometer
};

// Frame numbers are index * 100000 + k, user ids offset by index * 1000, so several runs can be
// measured together.
inline SimulatedRun track_simulated(const simulate::RecordingSpec& rec,
                                    simulate::SplitAssets& assets, int index) {
  simulate::KinectSimulator sim(simulate::recording_scene(rec, assets));
  Tracker tracker;
  SimulatedRun run;
  run.name = fmt::format("{} ({}, {}, {}, {:.2f} m, camera {:.2f} m tilted {:+.0f})", rec.name,
                         rec.scenario, rec.clip.empty() ? "poses" : rec.clip, rec.body,
                         rec.height_m, rec.camera.height_m, rec.camera.tilt_deg);
  simulate::SimulatedFrame f;
  capture::DepthFrame frame;
  frame.mm.resize(capture::kDepthPixels);
  frame.gravity = capture::gravity_from_accel(sim.accel());
  if (frame.gravity.norm() > 0) run.up = -frame.gravity.normalized();
  for (int k = 0; k < sim.frame_count(); ++k) {
    sim.render(k, f);
    frame.raw = f.raw;
    capture::disparity_to_mm(frame.raw, frame.mm);
    frame.sequence = static_cast<std::uint64_t>(k);
    frame.timestamp_us = frame.sequence * 33333;
    const TrackResult& r = tracker.track(frame);
    FrameRecord record = record_frame(index * 100000 + k, 0, r, sim.intrinsics());
    if (record.user_id) record.user_id += static_cast<std::uint32_t>(index) * 1000;
    run.records.push_back(record);
    TruthFrame t{index * 100000 + k, {}};
    for (const simulate::PersonTruth& p : f.people)
      t.people.push_back(TruthPerson{p.person, p.in_view, p.joints, p.visible});
    if (!t.people.empty()) run.truth.push_back(t);
  }
  run.report = evaluate_tracking(run.records, run.truth, true);
  return run;
}

}  // namespace mimic::tracking::test
