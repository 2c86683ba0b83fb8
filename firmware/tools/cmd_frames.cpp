// `mimic frames DIR [--expect N] [--json]`: checks a folder of rendered frames (frame_*.png, as
// `mimic render --truth` writes them, and as the daemon's demo will): how many there are, that the
// character is on screen in every one (render/frame_check.hpp: pixels that are not the backdrop),
// and that it moves (consecutive frames and the first against the others differ). Prints the
// figures; the exit status is 0 only when every check holds. The demos run it on what they made.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "firmware/core/error.hpp"
#include "firmware/core/json.hpp"
#include "firmware/render/frame_check.hpp"
#include "firmware/render/image_compare.hpp"
#include "firmware/render/png.hpp"

namespace mimic::tools {
namespace {

struct FramesArgs {
  std::string dir;
  int expect = 0;               // 0: any number >= 2
  double min_coverage = 0.005;  // of the pixels, in every frame
  double min_moving = 0.25;     // of the consecutive pairs
  bool json = false;
};

// A pair of frames "moves" when this fraction of the pixels changed by more than the threshold.
constexpr double kMovedFraction = 0.0005;
constexpr int kMovedThreshold = 16;

std::vector<std::filesystem::path> frame_files(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw error_at(dir.string(), "not a folder of frames (expected frame_*.png inside)");
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name.starts_with("frame_") && name.ends_with(".png"))
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

void run_frames(const FramesArgs& a) {
  const std::vector<std::filesystem::path> files = frame_files(a.dir);
  if (a.expect > 0 && static_cast<int>(files.size()) != a.expect)
    throw error_at(a.dir,
                   fmt::format("{} frames (frame_*.png), expected {}", files.size(), a.expect));
  if (files.size() < 2)
    throw error_at(a.dir, fmt::format("{} frames (frame_*.png): at least 2 are needed to see "
                                      "motion",
                                      files.size()));
  std::vector<double> coverage;
  std::vector<std::string> empty;
  int touching = 0, moving = 0;
  double largest_change = 0.0;  // from the first frame
  render::Image first, previous;
  for (std::size_t i = 0; i < files.size(); ++i) {
    render::Image frame = render::read_png(files[i]);
    if (i > 0 && (frame.width != first.width || frame.height != first.height))
      throw error_at(files[i].string(), fmt::format("{}x{}, the first frame is {}x{}", frame.width,
                                                    frame.height, first.width, first.height));
    const render::FrameFigures f = render::measure_frame(frame);
    coverage.push_back(f.coverage);
    if (f.coverage < a.min_coverage) empty.push_back(files[i].filename().string());
    if (f.touches_edge) ++touching;
    if (i == 0) {
      first = frame;
    } else {
      if (render::compare_images(previous, frame, kMovedThreshold).fraction_over >= kMovedFraction)
        ++moving;
      largest_change = std::max(
          largest_change, render::compare_images(first, frame, kMovedThreshold).fraction_over);
    }
    previous = std::move(frame);
  }
  std::vector<double> sorted = coverage;
  std::sort(sorted.begin(), sorted.end());
  const int pairs = static_cast<int>(files.size()) - 1;
  if (a.json) {
    const std::string json =
        JsonObject()
            .integer("frames", static_cast<long long>(files.size()))
            .raw("size", JsonArray().integer(first.width).integer(first.height).str())
            .number("coverage_min", sorted.front(), 5)
            .number("coverage_median", sorted[sorted.size() / 2], 5)
            .number("coverage_max", sorted.back(), 5)
            .integer("frames_without_character", static_cast<long long>(empty.size()))
            .integer("frames_touching_edge", touching)
            .integer("moving_pairs", moving)
            .integer("pairs", pairs)
            .number("largest_change_from_first", largest_change, 5)
            .str();
    std::printf("%s\n", json.c_str());
  } else {
    std::printf("%s: %zu frames %dx%d\n", a.dir.c_str(), files.size(), first.width, first.height);
    std::printf(
        "character on screen: %.2f %% of the pixels (min), %.2f %% (median), %.2f %% "
        "(max); %zu frames without it, %d touching the border\n",
        100 * sorted.front(), 100 * sorted[sorted.size() / 2], 100 * sorted.back(), empty.size(),
        touching);
    std::printf(
        "motion: %d of %d consecutive pairs differ; at most %.2f %% of the pixels "
        "changed from the first frame\n",
        moving, pairs, 100 * largest_change);
  }
  if (!empty.empty())
    throw error_at(a.dir, fmt::format("no character on screen in {} frame(s), first {} (under "
                                      "{:.2f} % of the pixels differ from the backdrop)",
                                      empty.size(), empty.front(), 100 * a.min_coverage));
  if (moving < a.min_moving * pairs)
    throw error_at(a.dir, fmt::format("the character hardly moves: {} of {} consecutive pairs "
                                      "differ (expected at least {:.0f} %)",
                                      moving, pairs, 100 * a.min_moving));
}

}  // namespace

void register_frames(CLI::App& app) {
  auto args = std::make_shared<FramesArgs>();
  CLI::App* cmd = app.add_subcommand(
      "frames", "Check rendered frames: their count, the character on screen, its motion");
  cmd->add_option("dir", args->dir, "Folder of frame_*.png (`mimic render --truth ... -o DIR/`)")
      ->required();
  cmd->add_option("--expect", args->expect, "The number of frames there must be")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--min-coverage", args->min_coverage,
                  "The least fraction of a frame's pixels the character covers (default 0.005)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--min-moving", args->min_moving,
                  "The least fraction of consecutive frame pairs that differ (default 0.25)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--json", args->json, "One JSON object on stdout");
  cmd->callback([args] { run_frames(*args); });
}

}  // namespace mimic::tools
