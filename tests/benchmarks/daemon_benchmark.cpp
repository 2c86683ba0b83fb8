// mimicd's figures (issue 12): a depth frame's arrival to its frame's submission to the GPU
// (median and 95th percentile; the renderer's own time apart: with Mesa's llvmpipe that is the
// CPU raster), CPU in % of one core with and without llvmpipe's threads, and resident memory,
// with the four sample characters of configs/mimic.toml prepared. Each benchmark runs mimicd for
// a 10 s simulated recording under fakenect, offscreen at 1280x720, and reads the figures mimicd
// writes at exit (--stats). Two scenes: a visitor (Boxing_Toes), and nobody in front (the same
// room with the body 8 m away, beyond the Kinect's range); and the visitor at 320x240, where the
// raster is short enough not to hold the next frame in the hand-off. The latency comes split by
// stage (the Kinect adapter's queue, tracking, filter + retarget + solve, the hand-off to the
// render thread, the render thread before its submission); CPU and steady RSS count from READY on
// (the start-up's preparation of four characters apart), the peak RSS from the start.
//
// Run from a Release build: build/release/tests/benchmarks/bench_daemon. The figures name this
// machine's load: compare runs made together, not across days; for a gain, A/B in one run:
// MIMIC_BENCH_MIMICD_B=/path/to/another/mimicd bench_daemon (A is this build's).
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

namespace {
namespace fs = std::filesystem;

const fs::path kBuild(MIMIC_BINARY_DIR);
const fs::path kSource(MIMIC_SOURCE_DIR);

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A simulated 10 s recording, made once.
fs::path recording(const std::string& name, const std::string& extra) {
  const fs::path dir = kBuild / "tests" / "benchmarks" / ("recording-" + name);
  if (fs::exists(dir / "INDEX.txt")) return dir;
  fs::remove_all(dir);
  const std::string command = "'" + (kBuild / "firmware/tools/mimic").string() +
                              "' simulate --bvh /usr/share/assimp/models/BVH/Boxing_Toes.bvh "
                              "--frames 300 --clutter --seed 3 " +
                              extra + " --out '" + dir.string() + "' > /dev/null";
  if (std::system(command.c_str()) != 0) return {};
  return dir;
}

std::string fmt_name(const std::string& head, int width, int height, const std::string& tail) {
  return head + std::to_string(width) + "x" + std::to_string(height) + tail;
}

// configs/mimic.toml as shipped (four characters, eight presets), drawn offscreen at this size.
fs::path config(int width, int height) {
  const fs::path file =
      kBuild / "tests" / "benchmarks" / fmt_name("mimic-", width, height, ".toml");
  std::string text = read(kSource / "configs" / "mimic.toml");
  text = std::regex_replace(text, std::regex("backend = \"kms\""), "backend = \"surfaceless\"");
  text = std::regex_replace(text, std::regex("width = 1920"), "width = " + std::to_string(width));
  text =
      std::regex_replace(text, std::regex("height = 1080"), "height = " + std::to_string(height));
  text = std::regex_replace(text, std::regex("file = \"characters/"),
                            "file = \"" + (kSource / "configs" / "characters").string() + "/");
  std::ofstream(file) << text;
  return file;
}

double number(const std::string& json, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"" + key + "\": ([-0-9.e]+)"))) return -1;
  return std::stod(m[1].str());
}
double nested(const std::string& json, const std::string& object, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"" + object + "\": \\{([^}]*)\\}"))) return -1;
  return number("{" + m[1].str() + "}", key);
}

// This build's mimicd, or with MIMIC_BENCH_MIMICD_B another build's (an A/B comparison: each
// scene runs A then B, interleaved, so both see the same load).
fs::path mimicd(bool b) {
  const char* other = std::getenv("MIMIC_BENCH_MIMICD_B");
  return b && other && *other ? fs::path(other) : kBuild / "firmware/app/mimicd";
}

void run_daemon(benchmark::State& state, const std::string& scene, const std::string& extra,
                int width, int height, bool b) {
  const fs::path rec = recording(scene, extra);
  if (rec.empty()) {
    state.SkipWithError("mimic simulate failed");
    return;
  }
  const fs::path conf = config(width, height);
  const fs::path stats =
      kBuild / "tests" / "benchmarks" /
      fmt_name("daemon-" + scene + "-", width, height, (b ? "-b.json" : ".json"));
  for (auto _ : state) {
    fs::remove(stats);
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::setenv("MIMIC_SAMPLES", MIMIC_SAMPLES_DIR, 1);
      ::setenv("MIMIC_CACHE", (fs::path(MIMIC_SAMPLES_DIR) / "caches").c_str(), 1);
      ::setenv("FAKENECT_PATH", rec.c_str(), 1);
      ::setenv("LD_LIBRARY_PATH", MIMIC_FAKENECT_DIR, 1);
      ::unsetenv("MIMIC_GPIO_SCRIPT");
      // As systemd starts it: without the host tools' heap tunables bench_main's restart set
      // (huge pages, no trimming, 64 MB of top pad), which mimicd's resident set would show.
      ::unsetenv("GLIBC_TUNABLES");
      const int fd = ::open((stats.string() + ".log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, 2);
      const std::string exe = mimicd(b).string();
      ::execl(exe.c_str(), exe.c_str(), "--config", conf.c_str(), "--state-dir",
              (kBuild / "tests/benchmarks/state").c_str(), "--stats", stats.c_str(), nullptr);
      ::_exit(127);
    }
    // The recording's 10 s and a second of start-up.
    std::this_thread::sleep_for(std::chrono::seconds(11));
    ::kill(pid, SIGTERM);
    int raw = 0;
    ::waitpid(pid, &raw, 0);
    if (!WIFEXITED(raw) || WEXITSTATUS(raw) != 0) {
      state.SkipWithError("mimicd did not stop cleanly (see its .log beside the stats)");
      return;
    }
  }
  const std::string json = read(stats);
  // CPU from READY to SIGTERM: the kiosk running, start-up's preparation of the characters apart.
  const double run = number(json, "run_seconds");
  state.counters["frames"] = number(json, "frames");
  state.counters["latency_median_ms"] = nested(json, "latency_ms", "median");
  state.counters["latency_p95_ms"] = nested(json, "latency_ms", "p95");
  state.counters["raster_median_ms"] = nested(json, "render_ms", "median");
  state.counters["raster_p95_ms"] = nested(json, "render_ms", "p95");
  // Where the latency goes (medians): the Kinect adapter's queue, the skeleton fit, filter +
  // retarget + solve, the hand-off to the render thread, the render thread before it submits.
  for (const char* stage : {"queue", "tracking", "solve", "handoff", "prepare"})
    state.counters[std::string(stage) + "_median_ms"] =
        nested(json, std::string(stage) + "_ms", "median");
  state.counters["cpu_pct_of_core"] = 100 * number(json, "run_cpu_seconds") / run;
  state.counters["llvmpipe_pct_of_core"] = 100 * number(json, "run_llvmpipe_seconds") / run;
  state.counters["cpu_pct_without_llvmpipe"] =
      100 * (number(json, "run_cpu_seconds") - number(json, "run_llvmpipe_seconds")) / run;
  state.counters["steady_rss_MB"] = number(json, "running_rss_bytes") / 1e6;
  state.counters["peak_rss_MB"] = number(json, "peak_rss_bytes") / 1e6;
  state.counters["dropped_depth_frames"] = number(json, "dropped_depth_frames");
}

// Registered at start: with MIMIC_BENCH_MIMICD_B, each scene's A and B runs side by side. The
// visitor again at 320x240, where llvmpipe's raster is short: what the pipeline itself adds.
struct Scene {
  const char* name;
  const char* simulate;
  int width, height;
};
const bool kRegistered = [] {
  const char* other = std::getenv("MIMIC_BENCH_MIMICD_B");
  const bool ab = other && *other;
  for (const Scene& scene :
       {Scene{"visitor", "", 1280, 720}, Scene{"nobody", "--distance 8", 1280, 720},
        Scene{"visitor", "", 320, 240}})
    for (const bool b : ab ? std::vector<bool>{false, true} : std::vector<bool>{false}) {
      const std::string title = fmt_name(std::string("BM_Daemon/") + scene.name + "/", scene.width,
                                         scene.height, ab ? (b ? "/B" : "/A") : "");
      benchmark::RegisterBenchmark(title.c_str(),
                                   [scene, b](benchmark::State& state) {
                                     run_daemon(state, scene.name, scene.simulate, scene.width,
                                                scene.height, b);
                                   })
          ->Iterations(1)
          ->Unit(benchmark::kSecond)
          ->UseRealTime();
    }
  return true;
}();

}  // namespace
