// mimic train -o FILE [...]: trains the tracker's body-part forest from the simulator
// (the simulator split's training side, firmware/tracking/training_plan.hpp; forest_training.hpp
// says how). Reproducible: the
// same options, inputs and build give the same bytes.
#include <chrono>
#include <cstdio>
#include <memory>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "firmware/core/error.hpp"
#include "firmware/core/log.hpp"
#include "firmware/simulate/split.hpp"
#include "firmware/tools/cli_policy.hpp"
#include "firmware/tracking/forest_training.hpp"
#include "firmware/tracking/training_plan.hpp"
#include "firmware/tracking/training_set.hpp"

namespace mimic::tools {
namespace {

struct TrainArgs {
  std::string out, meshes;
  int recordings = 32;
  std::uint64_t seed = 1;
  tracking::TrainingSetOptions set;
  tracking::ForestTrainingOptions forest;
};

void run_train(const TrainArgs& a) {
  if (a.recordings < 1) throw error_at("--recordings", "expected at least 1");
  const auto t0 = std::chrono::steady_clock::now();
  const auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  simulate::SplitAssets assets(a.meshes);
  tracking::TrainingSetOptions so = a.set;
  so.seed = a.seed;
  so.threads = a.forest.threads;
  const tracking::TrainingSet set =
      tracking::make_training_set(tracking::forest_training_recordings(a.recordings), assets, so);
  std::printf("training set: %zu frames, %zu pixels (%.0f s)\n", set.images.size(),
              set.samples.size(), seconds());
  tracking::ForestTrainingOptions fo = a.forest;
  fo.seed = a.seed;
  tracking::Forest forest = tracking::train_forest(set, fo);
  forest.info.description = fmt::format(
      "mimic train: the split's first {} training recordings, seed {}", a.recordings, a.seed);
  tracking::write_forest(a.out, forest);
  std::printf("%d trees, %zu nodes, %zu leaves -> %s (%.0f s)\n", forest.tree_count(),
              forest.nodes.size(), forest.leaves.size(), a.out.c_str(), seconds());
}

}  // namespace

void register_train(CLI::App& app) {
  auto a = std::make_shared<TrainArgs>();
  CLI::App* cmd =
      app.add_subcommand("train", "Train the tracker's body-part forest from simulated recordings");
  output_file(cmd->add_option("-o,--output", a->out,
                              "The model file to write (e.g. "
                              "configs/tracking/body_parts.forest)"))
      ->required();
  cmd->add_option("--meshes", a->meshes,
                  "Folder of the split's bodies (man.off, human-blend.off); default: the build's "
                  "samples/meshes");
  cmd->add_option("--recordings", a->recordings,
                  "The split's training recordings to learn from (simulate/split.hpp)")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "Seed of the recordings, pixels and trees")
      ->capture_default_str();
  cmd->add_option("--pixels", a->set.pixels_per_frame, "Pixels sampled per frame")
      ->capture_default_str();
  cmd->add_option("--stride", a->set.stride, "Every N-th frame of a recording is sampled")
      ->capture_default_str();
  cmd->add_option("--trees", a->forest.trees, "Trees")->capture_default_str();
  cmd->add_option("--depth", a->forest.max_depth, "Maximum tree depth")->capture_default_str();
  cmd->add_option("--features", a->forest.features, "Features tried per node")
      ->capture_default_str();
  cmd->add_option("--threads", a->forest.threads, "Threads (the bytes do not depend on them)")
      ->capture_default_str();
  cmd->callback([a] { run_train(*a); });
}

}  // namespace mimic::tools
