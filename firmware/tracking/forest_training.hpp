#pragma once
// Training the body-part forest (host side, `mimic train`), after Shotton et al. 2011 §3.3 with
// the leaf votes of Girshick et al. 2011:
//   - each tree learns from its own random subset of the training pixels;
//   - a node tries `features` random depth features (offsets uniform within offset_range pixel
//     metres; a share of them unary) with `thresholds` thresholds each drawn from the responses,
//     on at most node_samples of its pixels, and keeps the split of largest information gain of
//     the body-part labels (classes weighted by inverse frequency, so hands count as torsos do);
//   - it stops at max_depth, below 2 min_leaf pixels, or when nothing gains;
//   - a leaf keeps its most frequent part and, per joint, the mode of the offsets from its pixels'
//     points to that joint (mean shift over those within vote_radius_mm) with the share of its
//     pixels near that mode; the kVotesPerLeaf strongest.
// Trees train on `threads` threads, each with its own generator: the same set, options and seed
// give the same bytes.
#include <cstdint>

#include "firmware/tracking/forest.hpp"
#include "firmware/tracking/training_set.hpp"

namespace mimic::tracking {

struct ForestTrainingOptions {
  int trees = 3;
  int max_depth = 18;
  int min_leaf = 16;
  int features = 120;
  int thresholds = 20;
  int node_samples = 12000;
  int samples_per_tree = 0;   // 0: all of them
  double offset_range = 170;  // pixel metres at the feature image's scale (about 0.57 m)
  double unary_share = 0.3;
  double vote_radius_mm = 450;
  double vote_bandwidth_mm = 50;
  std::uint64_t seed = 1;
  int threads = 2;
};

Forest train_forest(const TrainingSet& set, const ForestTrainingOptions& options);

}  // namespace mimic::tracking
