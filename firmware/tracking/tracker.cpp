#include "firmware/tracking/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "firmware/core/error.hpp"
#include "firmware/tracking/background.hpp"
#include "firmware/tracking/body_fit.hpp"
#include "firmware/tracking/depth_features.hpp"
#include "firmware/tracking/depth_grid.hpp"
#include "firmware/tracking/extremities.hpp"
#include "firmware/tracking/floor.hpp"
#include "firmware/tracking/forest.hpp"
#include "firmware/tracking/joint_votes.hpp"
#include "firmware/tracking/segmentation.hpp"
#include "firmware/tracking/user_choice.hpp"
#include "firmware/tracking/user_points.hpp"

namespace mimic::tracking {
namespace {

using Index = std::size_t;

// Without a floor in view the floor frame still needs a height: a kiosk's sensor is about this
// high.
constexpr double kFallbackCameraHeightMm = 1000;
// A new floor estimate that disagrees with the one held is taken only after this many frames of
// disagreement (a large flat box in front of the camera is not the floor moving).
constexpr int kFloorChangeFrames = 15;

bool same_floor(const FloorPlane& a, const FloorPlane& b) {
  return std::abs(a.d - b.d) < 120 && a.normal.dot(b.normal) > std::cos(6 * M_PI / 180);
}

}  // namespace

struct Tracker::State {
  TrackerOptions options;
  DepthGrid grid;
  FloorOptions floor_options;
  FloorScratch floor_scratch;
  std::optional<FloorPlane> floor;
  int floor_disagree = 0;
  BackgroundOptions background_options;
  BackgroundModel background;
  std::vector<std::uint8_t> foreground;
  std::vector<std::uint8_t> protect;  // per cell: 0 nobody, 1 a person, 2 the followed user
  SegmentationOptions segmentation_options;
  Segmentation segmentation;
  UserChoiceOptions choice_options;
  UserChoice choice;
  UserPoints user;
  ExtremityScratch extremities;
  std::optional<Forest> forest;
  FeatureImage features;
  VoteOptions vote_options;
  VoteScratch votes;
  JointCandidates candidates;
  JointProposals proposals;
  BodyFitOptions fit_options;
  BodyFit fit;
  std::vector<std::uint8_t> labels;
  TrackResult result;

  explicit State(const TrackerOptions& o) : options(o) {
    if (o.detector == JointDetector::forest) {
      forest = read_forest(o.model.empty() ? default_forest_path() : o.model);
    } else if (!o.model.empty()) {
      throw error_at(o.model.string(),
                     "a model file with the extremities detector, which takes "
                     "none (give \"\" or the forest detector)");
    }
    if (!(o.area.x_min < o.area.x_max && o.area.z_min < o.area.z_max))
      throw error_at("[tracking] play area",
                     fmt::format("expected x_min < x_max and z_min < z_max, got x {} .. {}, "
                                 "z {} .. {}",
                                 o.area.x_min, o.area.x_max, o.area.z_min, o.area.z_max));
    if (o.hold_frames < 0 || o.confirm_frames < 1)
      throw error_at("[tracking]", "expected hold_frames >= 0 and confirm_frames >= 1");
    make_depth_grid(o.intrinsics, grid);
    reset_background(background);
    foreground.assign(kGridCells, 0);
    protect.assign(kGridCells, 0);
    make_segmentation(segmentation);
    make_user_points(user);
    make_extremity_scratch(extremities);
    features.depth.assign(kFeaturePixels, kFeatureBackground);
    make_vote_scratch(votes);
    floor_scratch.histogram.reserve(256);
    floor_scratch.inliers.reserve(kGridCells);
    labels.assign(capture::kDepthPixels, 0);
    choice_options.area = o.area;
    choice_options.hold_frames = o.hold_frames;
    choice_options.confirm_frames = o.confirm_frames;
    reset();
  }

  void reset() {
    floor.reset();
    floor_disagree = 0;
    reset_background(background);
    const std::uint32_t last = choice.last_id;
    choice = UserChoice{};
    choice.last_id = last;  // ids never repeat within one tracker
    reset_body_fit(fit);
    std::fill(labels.begin(), labels.end(), 0);
    result = TrackResult{};
    result.labels = labels;
  }

  void update_floor(const capture::DepthFrame& frame) {
    Eigen::Vector3d up = up_from_gravity(frame.gravity);
    if (up.isZero() && floor) up = floor->normal;
    const std::optional<FloorPlane> seen = find_floor(grid, up, floor_options, floor_scratch);
    if (!seen) return;
    if (!floor || same_floor(*floor, *seen)) {
      if (floor) {
        // Follow slowly: the floor does not move, its estimate jitters.
        floor->normal = (0.8 * floor->normal + 0.2 * seen->normal).normalized();
        floor->d = 0.8 * floor->d + 0.2 * seen->d;
      } else {
        floor = seen;
      }
      floor_disagree = 0;
    } else if (++floor_disagree >= kFloorChangeFrames) {
      floor = seen;
      floor_disagree = 0;
    }
  }

  FloorFrame current_frame(const capture::DepthFrame& frame) const {
    if (floor) return floor_frame(*floor);
    FloorPlane assumed;
    const Eigen::Vector3d up = up_from_gravity(frame.gravity);
    if (!up.isZero()) assumed.normal = up;
    assumed.d = kFallbackCameraHeightMm;
    return floor_frame(assumed);
  }

  // Per-pixel labels from the cells' people: a pixel takes its cell's person when its own depth
  // is near the cell's (the cell's block may straddle an edge).
  void write_labels(const capture::DepthFrame& frame, int user_person) {
    std::fill(labels.begin(), labels.end(), 0);
    const Segmentation& s = segmentation;
    int other = 2;
    for (int k = 0; k < s.person_count; ++k) {
      const std::uint8_t value =
          k == user_person ? 1 : static_cast<std::uint8_t>(std::min(255, other++));
      const PersonBlob& P = s.people[static_cast<Index>(k)];
      for (int cv = P.v0; cv <= P.v1; ++cv)
        for (int cu = P.u0; cu <= P.u1; ++cu) {
          const Index c = static_cast<Index>(cv * kGridWidth + cu);
          if (s.person[c] != k + 1) continue;
          const double zc = grid.z[c];
          const double tol =
              std::max(segmentation_options.jump_mm, segmentation_options.jump_fraction * zc);
          for (int v = cv * kGridStep; v < (cv + 1) * kGridStep; ++v)
            for (int u = cu * kGridStep; u < (cu + 1) * kGridStep; ++u) {
              const Index i = static_cast<Index>(v * capture::kDepthWidth + u);
              const double z = frame.mm[i];
              if (z > 0 && std::abs(z - zc) < tol) labels[i] = value;
            }
        }
    }
  }

  const TrackResult& track(const capture::DepthFrame& frame) {
    if (frame.mm.size() != static_cast<Index>(capture::kDepthPixels))
      throw Error(fmt::format("depth frame {}: expected {} depth values (640x480 mm), got {}",
                              frame.sequence, capture::kDepthPixels, frame.mm.size()));
    sample_depth_grid(frame.mm, grid);
    update_floor(frame);
    const FloorFrame floor_axes = current_frame(frame);
    foreground_cells(background, grid, background_options, foreground);
    std::optional<FloorFrame> seg_floor;
    if (floor) seg_floor = floor_axes;
    segment_people(grid, seg_floor, foreground, segmentation_options, segmentation);
    choose_user(choice, segmentation, choice_options);
    for (Index c = 0; c < static_cast<Index>(kGridCells); ++c) {
      const std::uint8_t k = segmentation.person[c];
      protect[c] = k == 0 ? 0 : k == choice.person + 1 ? 2 : 1;
    }
    update_background(background, grid, protect, background_options);
    write_labels(frame, choice.person);

    TrackResult& r = result;
    r.people = segmentation.person_count;
    r.floor_found = floor.has_value();
    r.floor =
        floor ? Eigen::Vector4d(floor->normal.x(), floor->normal.y(), floor->normal.z(), floor->d)
              : Eigen::Vector4d::Zero();
    r.labels = labels;
    r.limited_joints = 0;
    if (choice.user_id == 0) {
      r.user_id = 0;
      r.skeleton = Skeleton{};
      r.body_confidence = 0;
      reset_body_fit(fit);
    } else {
      if (choice.new_user) reset_body_fit(fit);
      r.user_id = choice.user_id;
      if (choice.person >= 0) {
        collect_user_points(grid, segmentation.person, static_cast<std::uint8_t>(choice.person + 1),
                            floor_axes, user);
        if (forest) {
          const PersonBlob& P = segmentation.people[static_cast<Index>(choice.person)];
          const int f = kGridStep / kFeatureScale;
          make_feature_image(frame.mm, labels, 1,
                             FeatureBox{f * P.u0, f * P.v0, f * P.u1 + f - 1, f * P.v1 + f - 1},
                             features);
          forest_candidates(*forest, features, user, options.intrinsics, vote_options,
                            fit.has_last ? &fit.last.position : nullptr, votes, candidates);
          choose_proposals(candidates, fit, proposals);
        } else {
          extremity_proposals(user, fit.model, extremities, proposals);
        }
        fit_skeleton(proposals, user, options.intrinsics, fit_options, fit, r.skeleton,
                     r.body_confidence, r.limited_joints);
      } else {
        hold_skeleton(fit_options, fit, r.skeleton, r.body_confidence);
      }
    }
    r.skeleton.timestamp_us = frame.timestamp_us;
    return r;
  }
};

Tracker::Tracker(const TrackerOptions& options) : state_(std::make_unique<State>(options)) {}
Tracker::~Tracker() = default;

const TrackResult& Tracker::track(const capture::DepthFrame& frame) {
  return state_->track(frame);
}

void Tracker::reset() {
  state_->reset();
}

}  // namespace mimic::tracking
