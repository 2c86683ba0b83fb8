#include "firmware/app/run_stats.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace mimic::app {

void Samples::add(double ms) {
  std::lock_guard lock(mutex_);
  ring_[count_ % kRing] = ms;
  ++count_;
}

std::size_t Samples::count() const {
  std::lock_guard lock(mutex_);
  return count_;
}

double Samples::percentile(double p) const {
  std::array<double, kRing> copy;
  std::size_t n = 0;
  {
    std::lock_guard lock(mutex_);
    n = std::min(count_, kRing);
    std::copy(ring_.begin(), ring_.begin() + static_cast<std::ptrdiff_t>(n), copy.begin());
  }
  if (n == 0) return 0;
  const auto k = static_cast<std::size_t>(
      std::clamp(std::lround(p * static_cast<double>(n - 1)), 0L, static_cast<long>(n - 1)));
  std::nth_element(copy.begin(), copy.begin() + static_cast<std::ptrdiff_t>(k),
                   copy.begin() + static_cast<std::ptrdiff_t>(n));
  return copy[k];
}

double Samples::median() const {
  return percentile(0.5);
}

namespace {
// utime + stime in seconds from a /proc stat line ("pid (name) state ..."), and the name.
bool stat_seconds(const std::filesystem::path& file, std::string& name, double& seconds) {
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line)) return false;
  // The name may hold spaces and parentheses: it ends at the last ')'. utime and stime are
  // fields 14 and 15.
  const auto open = line.find('('), close = line.rfind(')');
  if (open == std::string::npos || close == std::string::npos || close + 2 > line.size())
    return false;
  name = line.substr(open + 1, close - open - 1);
  std::istringstream rest(line.substr(close + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::strtod(field.c_str(), nullptr);
    if (i == 15) stime = std::strtod(field.c_str(), nullptr);
  }
  seconds = (utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
  return true;
}
}  // namespace

CpuTimes process_cpu_times() {
  CpuTimes t;
  std::string name;
  double seconds = 0;
  // The whole process, threads that have ended included (getrusage, not /proc/self/stat: under
  // qemu-user the emulator answers that file itself, with zero times).
  rusage usage{};
  if (::getrusage(RUSAGE_SELF, &usage) == 0)
    t.total = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
              static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) * 1e-6;
  std::error_code ec;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", ec))
    if (stat_seconds(task.path() / "stat", name, seconds) && name.starts_with("llvmpipe"))
      t.llvmpipe += seconds;
  return t;
}

Memory process_memory() {
  Memory m;
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    std::uint64_t* target = line.starts_with("VmRSS:")   ? &m.rss
                            : line.starts_with("VmHWM:") ? &m.peak
                                                         : nullptr;
    if (!target) continue;
    std::istringstream words(line.substr(6));
    std::uint64_t kb = 0;
    words >> kb;
    *target = kb * 1024;
  }
  return m;
}

}  // namespace mimic::app
