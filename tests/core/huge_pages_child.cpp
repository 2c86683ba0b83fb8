// A child for huge_pages_test: calls restart_with_huge_page_heap like a tool's main() and prints
// what it then has: its GLIBC_TUNABLES and its arguments.
#include <malloc.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "firmware/core/huge_pages.hpp"

int main(int argc, char** argv) {
  mimic::restart_with_huge_page_heap(argv);
  const char* t = std::getenv("GLIBC_TUNABLES");
  std::printf("tunables=%s\n", t ? t : "(unset)");
  for (int i = 1; i < argc; ++i) std::printf("arg=%s\n", argv[i]);
  // Where a 16 MB block comes from: a fresh mmap by default, the heap with the restart's tunables.
  const std::size_t size = 16u << 20;
  char* block = static_cast<char*>(std::malloc(size));
  if (!block) return 1;
  std::memset(block, 1, size);
  std::printf("mmapped=%zu\n", static_cast<std::size_t>(mallinfo2().hblkhd));
  std::free(block);
  return 0;
}
