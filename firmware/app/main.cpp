// mimicd: the kiosk daemon (firmware/app/daemon.hpp). Started by systemd (mimicd.service), or by
// hand for a look: `mimicd --config configs/mimic.toml` with MIMIC_SAMPLES and MIMIC_CACHE set.
//
// A replay: [kinect] source = "replay" restarts mimicd once under libfreenect's own fakenect
// (FAKENECT_PATH = the configured dump, fakenect's libfreenect.so first on LD_LIBRARY_PATH), so
// the Kinect adapter's production code replays it; a drop-in that sets both variables (the
// emulated board's) does the same without the restart.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "firmware/app/daemon.hpp"
#include "firmware/config/config.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/log.hpp"
#include "platform/kinect/kinect_source.hpp"

namespace {

constexpr const char* kUsage =
    "usage: mimicd [--config FILE] [--state-dir DIR] [--stats FILE]\n"
    "  --config FILE    the appliance config (default /etc/mimic/mimic.toml)\n"
    "  --state-dir DIR  where caches baked on the board go (default $STATE_DIRECTORY, else\n"
    "                   /var/lib/mimic)\n"
    "  --stats FILE     the run's figures as JSON at exit (latency, CPU, memory)\n"
    "Signals: SIGHUP reloads the config (a bad one is refused, the running one stays), SIGTERM\n"
    "stops. Exit status 78: the configuration cannot be used.\n";

// With source = "replay" and no fakenect yet: the same program again, under fakenect.
void replay_under_fakenect(const mimic::config::Appliance& appliance, char** argv) {
  if (appliance.kinect.source != "replay" || std::getenv("FAKENECT_PATH")) return;
  const std::filesystem::path dir = mimic::kinect::fakenect_library_dir();
  if (dir.empty())
    throw mimic::error_at(appliance.kinect.replay_where.str(),
                          "source = \"replay\" needs libfreenect's fakenect library (Debian's "
                          "libfreenect0.5 ships it); none was found");
  ::setenv("FAKENECT_PATH", appliance.kinect.replay.c_str(), 1);
  const char* old = std::getenv("LD_LIBRARY_PATH");
  const std::string path = dir.string() + (old && *old ? ":" + std::string(old) : "");
  ::setenv("LD_LIBRARY_PATH", path.c_str(), 1);
  mimic::log::info("replaying {} through fakenect ({})", appliance.kinect.replay.string(),
                   dir.string());
  ::execv("/proc/self/exe", argv);
  throw mimic::Error(std::string("cannot restart under fakenect: ") + std::strerror(errno));
}

}  // namespace

int main(int argc, char** argv) {
  mimic::app::DaemonOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "mimicd: %s needs a value\n%s", arg.c_str(), kUsage);
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--config") {
      options.config = value();
    } else if (arg == "--state-dir") {
      options.state_dir = value();
    } else if (arg == "--stats") {
      options.stats = value();
    } else if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else {
      std::fprintf(stderr, "mimicd: unknown argument '%s'\n%s", arg.c_str(), kUsage);
      return 2;
    }
  }
  try {
    mimic::config::Diagnostics diag;
    const mimic::config::Appliance appliance =
        mimic::config::read_appliance(options.config, mimic::app::daemon_load_options(), diag);
    if (diag.ok()) replay_under_fakenect(appliance, argv);
    return mimic::app::run_daemon(options);
  } catch (const mimic::Error& e) {
    mimic::log::error("{}", e.what());
    return mimic::app::kExitConfig;
  } catch (const std::exception& e) {
    mimic::log::error("internal error: {}", e.what());
    return mimic::app::kExitFailure;
  }
}
