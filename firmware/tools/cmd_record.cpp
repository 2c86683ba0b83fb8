// mimic record DIR [--frames N] [--rgb] [--serial S] [--force]: what the Kinect (or a fakenect
// replay: run under /usr/bin/fakenect DUMP mimic record ...) delivers, written as a fakenect dump.
#include <csignal>
#include <memory>

#include <CLI/CLI.hpp>

#include "firmware/capture/record.hpp"
#include "firmware/core/error.hpp"
#include "firmware/tools/cli_policy.hpp"
#include "platform/kinect/kinect_source.hpp"

namespace mimic::tools {
namespace {

std::atomic<bool> g_interrupted{
    false};  // set by SIGINT: the one signal-handler flag of this command
extern "C" void on_interrupt(int) {
  g_interrupted = true;
}

struct RecordArgs {
  std::string dir;
  int frames = 0;
  bool rgb = false;
  std::string serial;
  bool force = false;
};

void run_record(const RecordArgs& a) {
  if (a.frames < 0) throw error_at("--frames", "expected a count >= 0");
  capture::DumpWriter writer(a.dir, a.force);
  kinect::KinectOptions options;
  options.rgb = a.rgb;
  options.serial = a.serial;
  options.queue_frames = 64;
  kinect::KinectSource source(options);
  std::signal(SIGINT, on_interrupt);
  capture::RecordOptions ro;
  ro.frames = a.frames;
  const capture::RecordResult r = capture::record_dump(source, writer, ro, &g_interrupted);
  std::signal(SIGINT, SIG_DFL);
  if (r.frames == 0) throw error_at(a.dir, "recorded nothing (" + r.ended + ")");
  std::printf("%d frames -> %s (%s)\n", r.frames, a.dir.c_str(), r.ended.c_str());
}

}  // namespace

void register_record(CLI::App& app) {
  auto args = std::make_shared<RecordArgs>();
  CLI::App* cmd =
      app.add_subcommand("record", "Record the Kinect's depth stream as a fakenect dump");
  output_dir(
      cmd->add_option("DIR", args->dir, "Output folder (INDEX.txt, d-*.pgm, a-*.dump, r-*.ppm)"))
      ->required();
  cmd->add_option("--frames", args->frames,
                  "Stop after N depth frames (default: until Ctrl-C or the device is lost)");
  cmd->add_flag("--rgb", args->rgb, "Also record RGB frames (r-*.ppm)");
  cmd->add_option("--serial", args->serial,
                  "Camera serial of the Kinect to use when several are attached");
  cmd->add_flag("--force", args->force, "Replace a dump already in DIR");
  cmd->callback([args] { run_record(*args); });
}

}  // namespace mimic::tools
