// mimic track DIR [--truth truth.csv] [--out joints.csv] [--overlay OUT/] [--json]: runs the
// skeleton fit (firmware/tracking) over a fakenect dump read by the validating dump reader
// (capture/DumpSource; a damaged file is reported and skipped, not fatal) and reports the fit's
// measures (tracking/track_metrics.hpp): speed, acquisition, coverage, accuracy against truth.csv,
// plausibility. --overlay writes one PNG a frame and a contact sheet of a dozen (sheet.png).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "firmware/capture/dump_source.hpp"
#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/json.hpp"
#include "firmware/core/log.hpp"
#include "firmware/render/png.hpp"
#include "firmware/tools/cli_policy.hpp"
#include "firmware/tracking/overlay.hpp"
#include "firmware/tracking/track_metrics.hpp"
#include "firmware/tracking/tracker.hpp"
#include "firmware/tracking/truth_reader.hpp"

namespace mimic::tools {
namespace {

constexpr int kSheetFrames = 12;
constexpr int kSheetColumns = 4;

struct TrackArgs {
  std::string dir, truth, out, overlay;
  bool json = false;
  int frames = 0;
  tracking::PlayArea area;
  std::string model, detector = "extremities";
};

std::string report_json(const tracking::TrackReport& r, int damaged) {
  JsonObject s;
  s.integer("frames", r.frames).integer("damaged_frames", damaged);
  s.number("frame_ms_median", r.frame_ms_median, 3).number("frame_ms_p99", r.frame_ms_p99, 3);
  s.number("tracked_fraction", r.tracked_fraction, 4);
  if (r.acquire_frames)
    s.integer("acquire_frames", *r.acquire_frames);
  else
    s.null("acquire_frames");
  s.number("bone_length_cv", r.bone_length_cv, 4).number("max_jump_mm", r.max_jump_mm, 1);
  s.number("inside_silhouette", r.inside_silhouette, 4);
  s.number("speed_limited", r.speed_limited, 4);
  if (r.wrong_person_frames) {
    s.integer("accuracy_frames", r.accuracy_frames).number("mpjpe_mm", r.mpjpe_mm, 1);
    s.number("pck_10cm", r.pck_10cm, 4).number("confident_wrong", r.confident_wrong, 4);
    s.integer("wrong_person_frames", *r.wrong_person_frames);
    JsonObject per_joint;
    for (int j = 0; j < kJointCount; ++j) {
      const auto k = static_cast<std::size_t>(j);
      const std::optional<double> e =
          r.per_joint ? std::optional<double>((*r.per_joint)[k].mpjpe_mm) : std::nullopt;
      const std::optional<double> p =
          r.per_joint ? std::optional<double>((*r.per_joint)[k].pck_10cm) : std::nullopt;
      per_joint.raw(kJointNames[k],
                    JsonObject().number("mpjpe_mm", e, 1).number("pck_10cm", p, 4).str());
    }
    s.raw("per_joint", per_joint.str());
  }
  return s.str();
}

void print_summary(const tracking::TrackReport& r, int damaged) {
  const auto num = [](std::optional<double> v, int d) { return json_number(v, d); };
  std::printf("frames %d (damaged %d), frame ms median %.3f p99 %.3f\n", r.frames, damaged,
              r.frame_ms_median, r.frame_ms_p99);
  std::printf("tracked_fraction %s, acquire_frames %s\n", num(r.tracked_fraction, 3).c_str(),
              r.acquire_frames ? std::to_string(*r.acquire_frames).c_str() : "-");
  std::printf("bone_length_cv %s, max_jump_mm %s, inside_silhouette %s, speed_limited %s\n",
              num(r.bone_length_cv, 4).c_str(), num(r.max_jump_mm, 1).c_str(),
              num(r.inside_silhouette, 3).c_str(), num(r.speed_limited, 4).c_str());
  if (!r.wrong_person_frames) return;
  std::printf("mpjpe_mm %s, pck_10cm %s over %d frames; confident_wrong %s, wrong person in %d\n",
              num(r.mpjpe_mm, 1).c_str(), num(r.pck_10cm, 3).c_str(), r.accuracy_frames,
              num(r.confident_wrong, 4).c_str(), *r.wrong_person_frames);
  if (!r.per_joint) return;
  for (int j = 0; j < kJointCount; ++j) {
    const auto& a = (*r.per_joint)[static_cast<std::size_t>(j)];
    std::printf("  %-15s mpjpe %7.1f mm  pck %.3f\n",
                std::string(kJointNames[static_cast<std::size_t>(j)]).c_str(), a.mpjpe_mm,
                a.pck_10cm);
  }
}

std::string joints_header() {
  std::string h = "frame,timestamp,user_id,body_confidence";
  for (const auto& name : kJointNames)
    h += fmt::format(",{0}_x,{0}_y,{0}_z,{0}_state,{0}_confidence", name);
  return h + "\n";
}

std::string joints_row(int frame, const capture::DepthFrame& f, const tracking::TrackResult& r) {
  std::string row = fmt::format("{},{},{},{:.3f}", frame, f.device_timestamp,
                                r.skeleton.tracked ? r.user_id : 0u, r.body_confidence);
  for (int j = 0; j < kJointCount; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const char state = !r.skeleton.tracked                           ? 'N'
                       : r.skeleton.state[k] == JointState::Tracked  ? 'T'
                       : r.skeleton.state[k] == JointState::Inferred ? 'I'
                                                                     : 'N';
    row += fmt::format(",{:.1f},{:.1f},{:.1f},{},{:.3f}", r.skeleton.position(j, 0),
                       r.skeleton.position(j, 1), r.skeleton.position(j, 2), state,
                       r.skeleton.tracked ? r.skeleton.confidence[k] : 0.0f);
  }
  return row + "\n";
}

render::Image to_image(const tracking::OverlayImage& o) {
  return render::Image{o.width, o.height, o.rgb};
}

void run_track(const TrackArgs& a) {
  if (a.frames < 0) throw error_at("--frames", "expected a count >= 0");
  capture::DumpSource source(a.dir);
  const int depth_frames = source.index().depth_count();
  if (depth_frames == 0) throw error_at(a.dir, "the dump lists no depth frame (d-*.pgm)");
  tracking::TrackerOptions options;
  options.area = a.area;
  options.model = a.model;
  options.detector = a.detector == "forest" ? tracking::JointDetector::forest
                                            : tracking::JointDetector::extremities;
  tracking::Tracker tracker(options);
  std::vector<tracking::TruthFrame> truth;
  if (!a.truth.empty()) truth = tracking::read_truth_csv(a.truth);
  std::vector<const tracking::TruthFrame*> truth_of(static_cast<std::size_t>(depth_frames),
                                                    nullptr);
  for (const auto& t : truth)
    if (t.frame < depth_frames) truth_of[static_cast<std::size_t>(t.frame)] = &t;
  const std::filesystem::path overlay_dir(a.overlay);
  if (!a.overlay.empty()) std::filesystem::create_directories(overlay_dir);

  std::vector<int> sheet_frames;
  const int planned = a.frames > 0 ? std::min(a.frames, depth_frames) : depth_frames;
  for (int k = 0; k < kSheetFrames && k < planned; ++k)
    sheet_frames.push_back(static_cast<int>(std::lround((planned - 1) * (k + 0.5) / kSheetFrames)));
  std::vector<tracking::OverlayImage> tiles;
  std::vector<tracking::FrameRecord> records;
  std::string csv = joints_header();
  tracking::OverlayImage full, small;
  int damaged = 0;
  for (;;) {
    capture::SourceEvent ev;
    try {
      ev = source.next(std::chrono::milliseconds(1000));
    } catch (const Error& e) {
      ++damaged;
      log::warn("track: skipped a damaged file: {}", e.what());
      continue;
    }
    if (ev.kind == capture::SourceEvent::Kind::finished) break;
    if (ev.kind != capture::SourceEvent::Kind::frame) continue;
    const int frame = static_cast<int>(ev.frame.sequence);
    if (a.frames > 0 && frame >= a.frames) break;
    const auto t0 = std::chrono::steady_clock::now();
    const tracking::TrackResult& r = tracker.track(ev.frame);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    records.push_back(tracking::record_frame(frame, ms, r, options.intrinsics));
    if (!a.out.empty()) csv += joints_row(frame, ev.frame, r);
    if (!a.overlay.empty()) {
      std::optional<Skeleton> truth_skeleton;
      if (const tracking::TruthFrame* t = truth_of[static_cast<std::size_t>(frame)])
        for (const auto& p : t->people)
          if (p.person == 0) {
            truth_skeleton.emplace();
            truth_skeleton->tracked = true;
            truth_skeleton->position = p.position;
            truth_skeleton->state.fill(JointState::Tracked);
          }
      const Skeleton* ts = truth_skeleton ? &*truth_skeleton : nullptr;
      tracking::draw_overlay(ev.frame, r, ts, full, 1.0, options.intrinsics);
      render::write_png(overlay_dir / fmt::format("frame_{:05d}.png", frame), to_image(full));
      if (std::find(sheet_frames.begin(), sheet_frames.end(), frame) != sheet_frames.end()) {
        tracking::draw_overlay(ev.frame, r, ts, small, 0.5, options.intrinsics);
        tiles.push_back(small);
      }
    }
  }
  if (records.empty()) throw error_at(a.dir, "no depth frame could be read");
  const tracking::TrackReport report =
      tracking::evaluate_tracking(records, truth, !a.truth.empty());
  if (!a.out.empty()) write_file_atomic(a.out, csv);
  if (!a.overlay.empty() && !tiles.empty()) {
    tracking::OverlayImage sheet;
    tracking::contact_sheet(tiles, kSheetColumns, 4, sheet);
    render::write_png(overlay_dir / "sheet.png", to_image(sheet));
  }
  if (a.json)
    std::printf("%s\n", report_json(report, damaged).c_str());
  else
    print_summary(report, damaged);
}

}  // namespace

void register_track(CLI::App& app) {
  auto a = std::make_shared<TrackArgs>();
  CLI::App* cmd = app.add_subcommand(
      "track", "Fit the skeleton to a fakenect dump's depth and measure the fit");
  cmd->add_option("DIR", a->dir, "The fakenect dump (INDEX.txt, d-*.pgm, a-*.dump)")->required();
  cmd->add_option("--truth", a->truth,
                  "truth.csv of `mimic simulate`: adds mpjpe_mm, pck_10cm and per_joint");
  output_file(cmd->add_option("--out", a->out, "Write the fitted joints, one row a frame (CSV)"));
  output_dir(cmd->add_option("--overlay", a->overlay,
                             "Folder for one overlay PNG a frame and sheet.png (a dozen of them)"));
  cmd->add_flag("--json", a->json, "Print the measures as one JSON object");
  cmd->add_option("--frames", a->frames, "Stop after N depth frames (default: all)")
      ->check(CLI::Range(0, 10000000));
  cmd->add_option("--model", a->model,
                  "The body-part forest of --detector forest (`mimic train`; default: "
                  "$MIMIC_TRACKING_MODEL, else the installed one)");
  cmd->add_option("--detector", a->detector,
                  "Joint proposals: extremities (geodesic, no model) or forest (a trained "
                  "model, experimental)")
      ->check(CLI::IsMember({"forest", "extremities"}))
      ->capture_default_str();
  cmd->add_option("--x-min", a->area.x_min, "Play area across, metres")->capture_default_str();
  cmd->add_option("--x-max", a->area.x_max, "Play area across, metres")->capture_default_str();
  cmd->add_option("--z-min", a->area.z_min, "Play area from the sensor, metres")
      ->capture_default_str();
  cmd->add_option("--z-max", a->area.z_max, "Play area from the sensor, metres")
      ->capture_default_str();
  cmd->callback([a] { run_track(*a); });
}

}  // namespace mimic::tools
