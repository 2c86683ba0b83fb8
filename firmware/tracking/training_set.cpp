#include "firmware/tracking/training_set.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <thread>

#include "firmware/core/log.hpp"
#include "firmware/core/random.hpp"
#include "firmware/simulate/kinect_simulator.hpp"
#include "firmware/tracking/tracker.hpp"

namespace mimic::tracking {
namespace {

using Index = std::size_t;
using Joints = Eigen::Matrix<float, kJointCount, 3, Eigen::RowMajor>;
using J = Joint;

// Capsule radius of the bone ending at joint j, over the stature (a body of girth 1).
double bone_radius(int j) {
  switch (static_cast<J>(j)) {
    case J::Spine:
    case J::ShoulderCenter:
      return 0.08;  // the torso is wider than deep: its half width
    case J::Head:
      return 0.05;
    case J::ShoulderLeft:
    case J::ShoulderRight:
      return 0.04;
    case J::ElbowLeft:
    case J::ElbowRight:
      return 0.028;
    case J::WristLeft:
    case J::WristRight:
      return 0.024;
    case J::HandLeft:
    case J::HandRight:
      return 0.022;
    case J::HipLeft:
    case J::HipRight:
      return 0.06;
    case J::KneeLeft:
    case J::KneeRight:
      return 0.045;
    case J::AnkleLeft:
    case J::AnkleRight:
      return 0.032;
    case J::FootLeft:
    case J::FootRight:
      return 0.025;
    default:
      return 0.05;
  }
}

void simulate_one(const simulate::RecordingSpec& rec, const simulate::SceneSpec& scene,
                  const TrainingSetOptions& o, std::uint64_t index, TrainingSet& out) {
  simulate::KinectSimulator sim(scene);
  TrackerOptions topt;
  topt.detector = JointDetector::extremities;  // segmentation is all that is needed here
  topt.area.z_max = 5.0;                       // every training distance is followed
  topt.area.x_min = -2.0, topt.area.x_max = 2.0;
  Tracker tracker(topt);
  const int n = sim.frame_count();
  simulate::SimulatedFrame f;
  simulate::FrameLabels labels;
  capture::DepthFrame frame;
  frame.mm.resize(capture::kDepthPixels);
  frame.gravity = capture::gravity_from_accel(sim.accel());
  FeatureImage image;
  std::vector<int> pixels;
  std::uint64_t rng = splitmix64(o.seed ^ splitmix64(index + 1));
  const capture::Intrinsics Kf = feature_intrinsics(sim.intrinsics());
  // Does the 2x2 block of feature pixel (x, y) show the visitor (person 0)?
  const auto visitor_at = [&](int x, int y) {
    for (int dv = 0; dv < kFeatureScale; ++dv)
      for (int du = 0; du < kFeatureScale; ++du) {
        const auto i = static_cast<Index>((kFeatureScale * y + dv) * capture::kDepthWidth +
                                          kFeatureScale * x + du);
        if (labels.person[i] == 0) return true;
      }
    return false;
  };
  // Every frame goes through the tracker (it learns the background and keeps its user); every
  // stride-th is sampled.
  for (int k = 0; k < n; ++k) {
    const bool sampled = k % std::max(1, o.stride) == 0;
    sim.render(k, f, sampled ? &labels : nullptr);
    frame.raw = f.raw;
    capture::disparity_to_mm(frame.raw, frame.mm);
    frame.sequence = static_cast<std::uint64_t>(k);
    frame.timestamp_us = frame.sequence * 33333;
    const TrackResult& r = tracker.track(frame);
    if (!sampled || !r.skeleton.tracked || f.people.empty() || f.people.front().person != 0)
      continue;
    make_feature_image(frame.mm, r.labels, 1, FeatureBox{}, image);
    pixels.clear();
    std::size_t on_visitor = 0;
    for (int i = 0; i < kFeaturePixels; ++i)
      if (image.depth[static_cast<Index>(i)] != kFeatureBackground) {
        pixels.push_back(i);
        if (visitor_at(i % kFeatureWidth, i / kFeatureWidth)) ++on_visitor;
      }
    // The tracker follows someone else (or mostly not the visitor): nothing to learn here.
    if (pixels.size() < 50 || 10 * on_visitor < 8 * pixels.size()) continue;
    const auto frame_index = static_cast<std::uint32_t>(out.images.size());
    out.images.push_back(crop_feature_image(image));
    Joints joints = f.truth.cast<float>();
    out.joints.push_back(joints);
    // A random subset of the user's pixels (a partial Fisher-Yates shuffle).
    const Index take = std::min(pixels.size(), static_cast<Index>(o.pixels_per_frame));
    for (Index i = 0; i < take; ++i) {
      rng = splitmix64(rng);
      const Index pick = i + static_cast<Index>(rng % (pixels.size() - i));
      std::swap(pixels[i], pixels[pick]);
      const int x = pixels[i] % kFeatureWidth, y = pixels[i] / kFeatureWidth;
      TrainingSample s;
      s.frame = frame_index;
      s.x = static_cast<std::uint16_t>(x);
      s.y = static_cast<std::uint16_t>(y);
      s.depth = image.at(x, y);
      s.inv_m = 1000.0f / static_cast<float>(s.depth);
      s.point = capture::back_project(Kf, x, y, s.depth).cast<float>();
      s.part = static_cast<std::uint8_t>(
          visitor_at(x, y) ? body_part(s.point, joints, rec.height_m * 1000, rec.girth) : kNotBody);
      out.samples.push_back(s);
    }
  }
}

}  // namespace

int body_part(const Eigen::Vector3f& p, const Joints& joints, double stature_mm, double girth) {
  int best = kNotBody;
  // Farther than this outside every capsule: not body. The user's segmented pixels are nearly all
  // body; capsules are a rough body, so only what lies well outside them is not.
  double best_score = 120;
  for (int j = 1; j < kJointCount; ++j) {
    const int parent = kJointParent[static_cast<Index>(j)];
    const Eigen::Vector3d a = joints.row(parent).transpose().cast<double>();
    const Eigen::Vector3d b = joints.row(j).transpose().cast<double>();
    const Eigen::Vector3d d = b - a;
    const double l2 = d.squaredNorm();
    const double t = l2 > 0 ? std::clamp((p.cast<double>() - a).dot(d) / l2, 0.0, 1.0) : 0.0;
    const double distance = (p.cast<double>() - (a + t * d)).norm();
    const double score = distance - bone_radius(j) * stature_mm * girth;
    if (score < best_score) {
      best_score = score;
      best = t < 0.5 ? parent : j;
    }
  }
  return best;
}

TrainingSet make_training_set(const std::vector<simulate::RecordingSpec>& recordings,
                              simulate::SplitAssets& assets, const TrainingSetOptions& o) {
  // The scenes first, on this thread (the assets are read once and shared).
  std::vector<simulate::SceneSpec> scenes;
  for (const simulate::RecordingSpec& r : recordings)
    scenes.push_back(simulate::recording_scene(r, assets));
  const int threads = std::max(1, o.threads);
  std::vector<TrainingSet> parts(recordings.size());
  std::vector<std::thread> workers;
  std::vector<std::exception_ptr> errors(static_cast<Index>(threads));
  for (int t = 0; t < threads; ++t)
    workers.emplace_back([&, t] {
      try {
        for (Index r = static_cast<Index>(t); r < recordings.size();
             r += static_cast<Index>(threads)) {
          simulate_one(recordings[r], scenes[r], o, r, parts[r]);
          log::info("train: recording {}/{}: {} frames, {} pixels", r + 1, recordings.size(),
                    parts[r].images.size(), parts[r].samples.size());
        }
      } catch (...) {
        errors[static_cast<Index>(t)] = std::current_exception();
      }
    });
  for (auto& w : workers) w.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  // Concatenated in recording order: the same set whatever the threads did when.
  TrainingSet set;
  for (TrainingSet& p : parts) {
    const auto base = static_cast<std::uint32_t>(set.images.size());
    for (TrainingSample& s : p.samples) s.frame += base;
    set.images.insert(set.images.end(), std::make_move_iterator(p.images.begin()),
                      std::make_move_iterator(p.images.end()));
    set.joints.insert(set.joints.end(), p.joints.begin(), p.joints.end());
    set.samples.insert(set.samples.end(), p.samples.begin(), p.samples.end());
  }
  return set;
}

}  // namespace mimic::tracking
