#include "firmware/tracking/forest_training.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <thread>

#include "firmware/core/error.hpp"
#include "firmware/core/log.hpp"
#include "firmware/core/random.hpp"

namespace mimic::tracking {
namespace {

using Index = std::size_t;
using Histogram = std::array<double, kBodyParts>;

double entropy(const Histogram& h) {
  double total = 0;
  for (const double v : h) total += v;
  if (!(total > 0)) return 0;
  double e = 0;
  for (const double v : h)
    if (v > 0) e -= v / total * std::log2(v / total);
  return e;
}

double sum(const Histogram& h) {
  double s = 0;
  for (const double v : h) s += v;
  return s;
}

// A node of the tree being built, named by its path (the root 1, children 2k and 2k + 1): its
// own generator is seeded from that name, so what it draws does not depend on which thread
// builds it or when, and sorting by name puts the nodes in breadth-first order with each
// node's two children side by side.
struct Built {
  std::uint64_t key = 0;
  bool leaf = false;
  ForestNode node;
  ForestLeaf leaf_data;
};

struct Task {
  std::uint64_t key;
  Index begin, end;
  int depth;
};

struct Tree {
  const TrainingSet& set;
  const ForestTrainingOptions& o;
  std::uint64_t seed;
  Histogram class_weight{};
  std::vector<std::uint32_t> samples;  // indices into set.samples, partitioned by node
  std::vector<std::uint32_t> buffer;   // the same size: a node's partition uses its own range
  // The work queue and the results, shared by the tree's workers.
  std::mutex mutex;
  std::condition_variable wake;
  std::vector<Task> tasks;
  int busy = 0;
  std::vector<Built> built;

  Tree(const TrainingSet& s, const ForestTrainingOptions& opt, std::uint64_t tree_seed)
      : set(s), o(opt), seed(tree_seed) {}

  float response(std::uint32_t i, const DepthFeature& f) const {
    const TrainingSample& s = set.samples[i];
    return feature_response(set.images[s.frame], s.x, s.y, s.depth, s.inv_m, f);
  }

  Histogram histogram(Index begin, Index end) const {
    Histogram h{};
    for (Index k = begin; k < end; ++k) {
      const int part = set.samples[samples[k]].part;
      h[static_cast<Index>(part)] += class_weight[static_cast<Index>(part)];
    }
    return h;
  }
};

// One worker's scratch.
struct Worker {
  Tree& tree;
  Random rng{0};
  std::vector<std::uint32_t> sub;
  std::vector<float> responses;
  std::vector<float> thresholds;
  std::vector<Histogram> bins;
  std::vector<int> side_count;
  std::vector<Eigen::Vector3f> offsets;

  explicit Worker(Tree& t) : tree(t) {}

  DepthFeature random_feature() {
    const ForestTrainingOptions& o = tree.o;
    const auto offset = [&] {
      return static_cast<std::int16_t>(std::lround((2 * rng.uniform() - 1) * o.offset_range));
    };
    DepthFeature f;
    f.ux = offset(), f.uy = offset();
    if (rng.uniform() >= o.unary_share) f.vx = offset(), f.vy = offset();
    return f;
  }

  ForestLeaf make_leaf(Index begin, Index end) {
    const TrainingSet& set = tree.set;
    const ForestTrainingOptions& o = tree.o;
    ForestLeaf leaf;
    const Histogram h = tree.histogram(begin, end);
    const Index part = static_cast<Index>(std::max_element(h.begin(), h.end()) - h.begin());
    leaf.part = static_cast<std::uint8_t>(part);
    leaf.part_share =
        static_cast<std::uint8_t>(std::lround(255 * h[part] / std::max(sum(h), 1e-12)));
    // Votes: per joint the mode of the offsets within vote_radius (mean shift, coarse to fine).
    const Index m = end - begin;
    struct Candidate {
      double weight;
      int joint;
      Eigen::Vector3f offset;
    };
    std::array<Candidate, kJointCount> found{};
    const float radius2 = static_cast<float>(o.vote_radius_mm * o.vote_radius_mm);
    const float h0 = static_cast<float>(o.vote_bandwidth_mm);
    for (int j = 0; j < kJointCount; ++j) {
      offsets.clear();
      for (Index k = begin; k < end; ++k) {
        const TrainingSample& s = set.samples[tree.samples[k]];
        const Eigen::Vector3f d = set.joints[s.frame].row(j).transpose() - s.point;
        if (d.squaredNorm() < radius2) offsets.push_back(d);
      }
      found[static_cast<Index>(j)] = {0, j, Eigen::Vector3f::Zero()};
      if (offsets.size() < 3) continue;
      Eigen::Vector3f mode = Eigen::Vector3f::Zero();
      for (const auto& d : offsets) mode += d;
      mode /= static_cast<float>(offsets.size());
      for (const float scale : {4.0f, 2.0f, 1.0f, 1.0f, 1.0f})
        for (int it = 0; it < 3; ++it) {
          const float h2 = scale * scale * h0 * h0;
          Eigen::Vector3f acc = Eigen::Vector3f::Zero();
          float w = 0;
          for (const auto& d : offsets) {
            const float d2 = (d - mode).squaredNorm();
            if (d2 < h2) acc += (1 - d2 / h2) * d, w += 1 - d2 / h2;
          }
          if (w > 0) mode = acc / w;
        }
      const float near2 = 4 * h0 * h0;
      int inliers = 0;
      for (const auto& d : offsets) inliers += (d - mode).squaredNorm() < near2;
      found[static_cast<Index>(j)] = {static_cast<double>(inliers) / static_cast<double>(m), j,
                                      mode};
    }
    std::stable_sort(found.begin(), found.end(),
                     [](const Candidate& a, const Candidate& b) { return a.weight > b.weight; });
    for (Index k = 0; k < static_cast<Index>(kVotesPerLeaf); ++k) {
      const Candidate& c = found[k];
      const int w = static_cast<int>(std::lround(255 * c.weight));
      if (w < 13) break;  // under 5 %: noise
      LeafVote& v = leaf.votes[k];
      v.joint = static_cast<std::uint8_t>(c.joint);
      v.weight = static_cast<std::uint8_t>(std::min(255, w));
      for (int a = 0; a < 3; ++a)
        v.offset[static_cast<Index>(a)] = static_cast<std::int16_t>(std::lround(c.offset[a]));
    }
    return leaf;
  }

  struct Split {
    DepthFeature feature;
    float threshold = 0;
    double gain = 0;
  };

  // The best split of [begin, end): feature, threshold and gain (gain 0: none).
  Split best_split(Index begin, Index end) {
    const TrainingSet& set = tree.set;
    const ForestTrainingOptions& o = tree.o;
    const Histogram& cw = tree.class_weight;
    const Index m = end - begin;
    sub.clear();
    if (m > static_cast<Index>(o.node_samples)) {
      for (int k = 0; k < o.node_samples; ++k) sub.push_back(tree.samples[begin + rng.below(m)]);
    } else {
      sub.assign(tree.samples.begin() + static_cast<std::ptrdiff_t>(begin),
                 tree.samples.begin() + static_cast<std::ptrdiff_t>(end));
    }
    Histogram all{};
    for (const std::uint32_t i : sub) {
      const int part = set.samples[i].part;
      all[static_cast<Index>(part)] += cw[static_cast<Index>(part)];
    }
    const double h_all = entropy(all), w_all = sum(all);
    const double min_side =
        static_cast<double>(o.min_leaf) * static_cast<double>(sub.size()) / static_cast<double>(m);
    Split best;
    responses.resize(sub.size());
    bins.resize(static_cast<Index>(o.thresholds) + 1);
    side_count.resize(static_cast<Index>(o.thresholds) + 1);
    for (int f = 0; f < o.features; ++f) {
      const DepthFeature feature = random_feature();
      for (Index k = 0; k < sub.size(); ++k) responses[k] = tree.response(sub[k], feature);
      thresholds.clear();
      for (int t = 0; t < o.thresholds; ++t) thresholds.push_back(responses[rng.below(sub.size())]);
      std::sort(thresholds.begin(), thresholds.end());
      thresholds.erase(std::unique(thresholds.begin(), thresholds.end()), thresholds.end());
      const Index nt = thresholds.size();
      for (Index b = 0; b <= nt; ++b) bins[b].fill(0), side_count[b] = 0;
      for (Index k = 0; k < sub.size(); ++k) {
        // Bin b: the sample goes left for thresholds b.. (response < threshold).
        const Index b = static_cast<Index>(
            std::upper_bound(thresholds.begin(), thresholds.end(), responses[k]) -
            thresholds.begin());
        const int part = set.samples[sub[k]].part;
        bins[b][static_cast<Index>(part)] += cw[static_cast<Index>(part)];
        ++side_count[b];
      }
      Histogram left{};
      int left_count = 0;
      for (Index t = 0; t < nt; ++t) {
        for (Index c = 0; c < static_cast<Index>(kBodyParts); ++c) left[c] += bins[t][c];
        left_count += side_count[t];
        const int right_count = static_cast<int>(sub.size()) - left_count;
        if (left_count < min_side || right_count < min_side) continue;
        Histogram right{};
        for (Index c = 0; c < static_cast<Index>(kBodyParts); ++c) right[c] = all[c] - left[c];
        const double wl = sum(left), wr = w_all - wl;
        const double gain = h_all - (wl * entropy(left) + wr * entropy(right)) / w_all;
        if (gain > best.gain) best = {feature, thresholds[t], gain};
      }
    }
    return best;
  }

  // Builds one node; returns the children's tasks (none for a leaf).
  int process(const Task& t, std::array<Task, 2>& children, Built& out) {
    const ForestTrainingOptions& o = tree.o;
    rng = Random(splitmix64(tree.seed ^ splitmix64(t.key)));
    out.key = t.key;
    const Index m = t.end - t.begin;
    Split split;
    if (t.depth < o.max_depth && m >= 2 * static_cast<Index>(o.min_leaf) &&
        entropy(tree.histogram(t.begin, t.end)) > 1e-9)
      split = best_split(t.begin, t.end);
    if (!(split.gain > 1e-4)) {
      out.leaf = true;
      out.leaf_data = make_leaf(t.begin, t.end);
      return 0;
    }
    // Stable partition within the node's own range: left (response < threshold) first.
    Index l = t.begin, r = t.begin;
    for (Index k = t.begin; k < t.end; ++k) {
      const std::uint32_t i = tree.samples[k];
      if (tree.response(i, split.feature) < split.threshold)
        tree.samples[l++] = i;
      else
        tree.buffer[r++] = i;
    }
    std::copy(tree.buffer.begin() + static_cast<std::ptrdiff_t>(t.begin),
              tree.buffer.begin() + static_cast<std::ptrdiff_t>(r),
              tree.samples.begin() + static_cast<std::ptrdiff_t>(l));
    out.leaf = false;
    out.node.feature = split.feature;
    out.node.threshold = split.threshold;
    children[0] = {2 * t.key, t.begin, l, t.depth + 1};
    children[1] = {2 * t.key + 1, l, t.end, t.depth + 1};
    return 2;
  }

  void run() {
    for (;;) {
      Task t;
      {
        std::unique_lock lock(tree.mutex);
        tree.wake.wait(lock, [&] { return !tree.tasks.empty() || tree.busy == 0; });
        if (tree.tasks.empty()) return;  // nothing queued and nobody working: done
        t = tree.tasks.back();
        tree.tasks.pop_back();
        ++tree.busy;
      }
      std::array<Task, 2> children;
      Built b;
      const int n = process(t, children, b);
      {
        std::lock_guard lock(tree.mutex);
        tree.built.push_back(b);
        for (int k = n - 1; k >= 0; --k) tree.tasks.push_back(children[static_cast<Index>(k)]);
        --tree.busy;
      }
      tree.wake.notify_all();
    }
  }
};

// Trains one tree on `threads` threads; returns its nodes and leaves in breadth-first order.
void train_tree(Tree& tree, Index n_samples, int threads, std::vector<ForestNode>& nodes,
                std::vector<ForestLeaf>& leaves) {
  const TrainingSet& set = tree.set;
  Random pick(tree.seed);
  const Index total = set.samples.size();
  tree.samples.clear();
  if (n_samples >= total) {
    for (Index i = 0; i < total; ++i) tree.samples.push_back(static_cast<std::uint32_t>(i));
  } else {
    for (Index i = 0; i < n_samples; ++i)
      tree.samples.push_back(static_cast<std::uint32_t>(pick.below(total)));
    std::sort(tree.samples.begin(), tree.samples.end());  // frame order: probes stay in cache
  }
  tree.buffer.resize(tree.samples.size());
  Histogram count{};
  for (const std::uint32_t i : tree.samples) count[set.samples[i].part] += 1;
  double present = 0;
  for (const double c : count) present += c > 0;
  for (Index c = 0; c < count.size(); ++c)
    tree.class_weight[c] =
        count[c] > 0 ? static_cast<double>(tree.samples.size()) / (present * count[c]) : 0;
  tree.tasks = {{1, 0, tree.samples.size(), 0}};
  std::vector<std::thread> pool;
  for (int w = 0; w < threads; ++w)
    pool.emplace_back([&tree] {
      Worker worker(tree);
      worker.run();
    });
  for (auto& t : pool) t.join();
  // Breadth-first by name; a node's children (2k, 2k + 1) are then neighbours.
  std::sort(tree.built.begin(), tree.built.end(),
            [](const Built& a, const Built& b) { return a.key < b.key; });
  nodes.clear();
  leaves.clear();
  // Position of each key, for the children.
  std::vector<std::pair<std::uint64_t, std::int32_t>> position;
  position.reserve(tree.built.size());
  for (Index i = 0; i < tree.built.size(); ++i)
    position.emplace_back(tree.built[i].key, static_cast<std::int32_t>(i));
  for (const Built& b : tree.built) {
    ForestNode node = b.node;
    if (b.leaf) {
      node = ForestNode{};
      node.child = -static_cast<std::int32_t>(leaves.size()) - 1;
      leaves.push_back(b.leaf_data);
    } else {
      const auto it = std::lower_bound(position.begin(), position.end(),
                                       std::pair<std::uint64_t, std::int32_t>{2 * b.key, -1});
      node.child = it->second;
    }
    nodes.push_back(node);
  }
}

}  // namespace

Forest train_forest(const TrainingSet& set, const ForestTrainingOptions& o) {
  if (set.samples.empty()) throw Error("train: no training pixels (did any recording see a user?)");
  if (o.trees < 1 || o.trees > 16) throw error_at("--trees", "expected 1 .. 16");
  const Index n =
      o.samples_per_tree > 0 ? static_cast<Index>(o.samples_per_tree) : set.samples.size();
  Forest f;
  for (int t = 0; t < o.trees; ++t) {
    Tree tree(set, o, splitmix64(o.seed * std::uint64_t{1000003} + static_cast<std::uint64_t>(t)));
    std::vector<ForestNode> nodes;
    std::vector<ForestLeaf> leaves;
    train_tree(tree, n, std::max(1, o.threads), nodes, leaves);
    log::info("train: tree {} of {}: {} nodes, {} leaves", t + 1, o.trees, nodes.size(),
              leaves.size());
    const auto node_base = static_cast<std::int32_t>(f.nodes.size());
    const auto leaf_base = static_cast<std::int32_t>(f.leaves.size());
    f.roots.push_back(node_base);
    for (ForestNode node : nodes) {
      node.child = node.child >= 0 ? node.child + node_base : node.child - leaf_base;
      f.nodes.push_back(node);
    }
    f.leaves.insert(f.leaves.end(), leaves.begin(), leaves.end());
  }
  f.info.seed = o.seed;
  f.info.frames = static_cast<std::uint32_t>(set.images.size());
  f.info.samples = static_cast<std::uint32_t>(n);
  f.info.max_depth = static_cast<std::uint32_t>(o.max_depth);
  f.info.features_per_node = static_cast<std::uint32_t>(o.features);
  return f;
}

}  // namespace mimic::tracking
