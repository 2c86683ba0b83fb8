#include "firmware/core/huge_pages.hpp"

#include <unistd.h>

#include <cstdlib>
#include <string>

namespace mimic {

void restart_with_huge_page_heap(char** argv) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  (void)argv;
#else
  if (!argv || !argv[0] || std::getenv("MIMIC_NO_HUGE_PAGES")) return;
  const char* current = std::getenv("GLIBC_TUNABLES");
  const std::string tunables = current ? current : "";
  if (tunables.find("glibc.malloc.hugetlb") != std::string::npos) return;  // set (by us or anyone)
  const std::string value = tunables.empty() ? kHeapTunables : tunables + ":" + kHeapTunables;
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
