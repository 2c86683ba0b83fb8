// A child for huge_pages_test: calls restart_with_huge_page_heap like a tool's main() and prints
// what it then has: its GLIBC_TUNABLES and its arguments.
#include <cstdio>
#include <cstdlib>

#include "firmware/core/huge_pages.hpp"

int main(int argc, char** argv) {
  mimic::restart_with_huge_page_heap(argv);
  const char* t = std::getenv("GLIBC_TUNABLES");
  std::printf("tunables=%s\n", t ? t : "(unset)");
  for (int i = 1; i < argc; ++i) std::printf("arg=%s\n", argv[i]);
  return 0;
}
