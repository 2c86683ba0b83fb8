#pragma once
// mimicd's frame thread: depth frame -> skeleton fit (tracking) -> filter and retarget (motion)
// -> reduced solve (deform), all through the one scene set-up (firmware/scene), then the packet
// for the render thread. Depth frames come from the Kinect adapter's own event thread through
// its one-frame queue (the newest wins); with no depth frame (nobody in front, no Kinect) it
// clocks itself at the display rate so the character eases back to rest and idles (attract
// mode: at a third of the display rate). Button actions and reloads reach it between frames.
// Allocation-free per frame once warm.
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "firmware/app/frame_packet.hpp"
#include "firmware/app/kiosk.hpp"
#include "firmware/app/latest_slot.hpp"
#include "firmware/config/config.hpp"
#include "firmware/scene/scene.hpp"
#include "firmware/tracking/overlay.hpp"
#include "firmware/tracking/tracker.hpp"
#include "platform/kinect/kinect_source.hpp"

namespace mimic::app {

struct PipelineOptions {
  double lost_seconds = 0.5;  // no followed skeleton this long: nobody in front (attract)
  int fps = 30;               // the self-clocked rate without depth frames
  bool installer_view = false;
  // Fault injection for the watchdog's test (MIMIC_STALL=frame:SECONDS): the thread stops moving
  // this long after it started, as a hang would; < 0: never.
  double stall_after = -1;
};

PipelineOptions pipeline_options(const config::Appliance& appliance);

// A scene and the tracker made for one configuration (start-up, or a reload).
struct Stage {
  std::shared_ptr<scene::Scene> scene;
  std::unique_ptr<tracking::Tracker> tracker;
  PipelineOptions options;
};

class Pipeline {
 public:
  Pipeline(Stage stage, kinect::KinectSource& source, LatestSlot<FramePacket>& out);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  void start();
  void stop();  // joins

  // From the control thread; applied before the next frame.
  void act(config::ButtonAction action);
  void replace(Stage stage);  // a reload: the new scene starts at its first character, at rest

  // What the control thread reads every turn (no lock, no allocation)...
  KioskMode mode() const { return static_cast<KioskMode>(mode_now_.load()); }
  bool kinect_present() const { return kinect_now_.load(); }
  std::uint64_t character_key() const { return key_now_.load(); }
  // ... and once a second for the STATUS line.
  struct Names {
    std::string character, preset;
  };
  Names names() const;
  const Heartbeat& heartbeat() const { return heartbeat_; }
  std::string failure() const;  // why the thread ended (an unexpected error), empty while it runs

 private:
  void run();
  bool apply_pending();  // true when an action or a new stage was applied
  void apply(config::ButtonAction action);
  void character_changed();
  void show_no_depth();
  void publish(std::span<const float> transforms, bool from_depth, const capture::DepthFrame* frame,
               double time, double dt);
  void update_names();

  kinect::KinectSource& source_;
  LatestSlot<FramePacket>& out_;
  Stage stage_;
  std::atomic<bool> stop_{false};
  Heartbeat heartbeat_;

  mutable std::mutex mutex_;  // guards the pending inputs and the status
  std::vector<config::ButtonAction> pending_actions_;
  std::vector<config::ButtonAction> actions_;  // the frame thread's copy (swapped, no allocation)
  std::vector<int> preset_counts_;
  std::unique_ptr<Stage> pending_stage_;
  Names names_;
  std::atomic<int> mode_now_{static_cast<int>(KioskMode::attract)};
  std::atomic<bool> kinect_now_{false};
  std::atomic<std::uint64_t> key_now_{0};
  std::string failure_;

  // Frame-thread state.
  std::uint64_t character_key_ = 1;
  render::Character character_;
  Eigen::Vector3f pivot_ = Eigen::Vector3f::Zero(), up_ = Eigen::Vector3f::UnitY();
  float height_ = 1.0f;
  double sway_ = 1.0;  // the idle motion's weight: 1 in attract mode, eased out for a visitor
  bool kinect_present_ = false;
  bool user_present_ = false;
  std::chrono::steady_clock::time_point last_user_{};
  // The current depth frame's stages (FramePacket::picked, tracked).
  std::chrono::steady_clock::time_point picked_{}, tracked_{};
  KioskMode mode_ = KioskMode::attract;
  bool installer_view_ = false;
  tracking::OverlayImage overlay_;
  std::uint64_t overlay_version_ = 0;
  Skeleton nobody_;  // untracked: what a step without a depth frame takes while nobody is in front
  // The last depth frame's fit: what a step between two depth frames takes while a visitor is
  // followed (frames slower than the display's clock must not ease the character to rest).
  Skeleton held_;
  std::uint64_t fitted_sequence_ = 0;  // the last depth frame fitted: the pose's source
  std::thread thread_;
};

}  // namespace mimic::app
