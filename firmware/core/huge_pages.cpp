#include "firmware/core/huge_pages.hpp"

#include <unistd.h>

#include <cstdlib>
#include <string>

namespace mimic {
namespace {

// Huge pages, and a heap that keeps what it was given: blocks up to 32 MB come from the heap
// rather than from fresh mmaps, the heap is not trimmed back to the kernel (64 MB of slack when it
// grows), and the tool's few threads share the one heap, so memory freed by one phase is what the
// next phase gets, already faulted in.
constexpr const char* kTunables =
    "glibc.malloc.hugetlb=1:glibc.malloc.mmap_threshold=33554432:"
    "glibc.malloc.trim_threshold=4294967295:glibc.malloc.top_pad=67108864:"
    "glibc.malloc.arena_max=1";

}  // namespace

void restart_with_huge_page_heap(char** argv) {
#if defined(__SANITIZE_ADDRESS__)
  (void)argv;
#else
  if (!argv || !argv[0] || std::getenv("MIMIC_NO_HUGE_PAGES")) return;
  const char* current = std::getenv("GLIBC_TUNABLES");
  const std::string tunables = current ? current : "";
  if (tunables.find("glibc.malloc.hugetlb") != std::string::npos) return;  // set (by us or anyone)
  const std::string value = tunables.empty() ? kTunables : tunables + ":" + kTunables;
  if (setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // Still here: no restart. Put the environment back so that children see what we were given.
  if (current) {
    setenv("GLIBC_TUNABLES", current, 1);
  } else {
    unsetenv("GLIBC_TUNABLES");
  }
#endif
}

}  // namespace mimic
