#pragma once
// mimicd, the board's program: reads and checks the appliance config, makes every configured
// character ready (its cache mapped, baked on the board when missing or stale, each preset's
// handle system factored), then runs three threads of its own beside the Kinect adapter's: the
// frame thread (pipeline.hpp), the render thread (render_loop.hpp) and this control thread, which
// reads the buttons, drives the LED, handles SIGTERM (stop within a second) and SIGHUP (reload;
// a configuration that fails `mimic check`'s rules is refused and the running one kept), and
// speaks systemd's notify protocol: READY, a STATUS line, WATCHDOG pings only while the frame
// and render threads both make progress.
#include <filesystem>

#include "firmware/config/config.hpp"

namespace mimic::app {

// Exit statuses: 0 stopped by a signal; 78 (EX_CONFIG) the configuration cannot be used, which
// the unit does not restart (RestartPreventExitStatus=78); 1 anything else.
inline constexpr int kExitConfig = 78;
inline constexpr int kExitFailure = 1;

struct DaemonOptions {
  std::filesystem::path config = "/etc/mimic/mimic.toml";
  // Caches baked on the board: $STATE_DIRECTORY (systemd's StateDirectory=) or /var/lib/mimic.
  std::filesystem::path state_dir;
  // Where the run's figures go as JSON at exit (the daemon benchmark); empty: nowhere.
  std::filesystem::path stats;
};

// ${MIMIC_SAMPLES}: the environment's, else the installed data beside this program
// (/usr/bin/mimicd -> /usr/share/mimic/samples). ${MIMIC_CACHE}: the environment's, else
// ${MIMIC_SAMPLES}/caches.
config::LoadOptions daemon_load_options();

// Runs until SIGTERM or SIGINT; returns the exit status.
int run_daemon(const DaemonOptions& options);

}  // namespace mimic::app
