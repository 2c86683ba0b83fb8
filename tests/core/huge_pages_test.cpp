// restart_with_huge_page_heap (firmware/core/huge_pages.hpp): the restarted program has the
// tunables (and they take effect: a 16 MB block comes from the heap, not from an mmap), its own
// arguments, and any tunable it was given; the restart can be refused. Under qemu-user (the cross
// builds' tests) the exec of /proc/self/exe cannot start an emulated program again, so there the
// test checks the other promise: the program goes on as it was started, nothing lost.
#include <cstdio>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "firmware/core/huge_pages.hpp"

using ::testing::HasSubstr;
using ::testing::Not;

namespace {

constexpr bool kEmulated = sizeof(MIMIC_TEST_EMULATOR) > 1;

std::string run(const std::string& environment) {
  const std::string command =
      environment + " " + MIMIC_TEST_EMULATOR + " " + HUGE_PAGES_CHILD + " 'two words' -x 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return "popen failed";
  std::string out;
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
  pclose(pipe);
  return out;
}

TEST(HugePages, RestartsOnceWithTheTunableAndTheSameArguments) {
  const std::string out = run("env -u GLIBC_TUNABLES -u MIMIC_NO_HUGE_PAGES");
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  EXPECT_THAT(out, HasSubstr("tunables=(unset)"));  // the sanitizer's allocator: no restart
#else
  if (kEmulated) {
    EXPECT_THAT(out, HasSubstr("tunables=(unset)"));  // no restart, and the program went on
    EXPECT_THAT(out, HasSubstr("arg=two words\narg=-x\n"));
    return;
  }
  EXPECT_THAT(out, HasSubstr(std::string("tunables=") + mimic::kHeapTunables + "\n"));
  EXPECT_THAT(out, HasSubstr("mmapped=0\n"));  // the heap, not a fresh mmap
#endif
  EXPECT_THAT(out, HasSubstr("arg=two words\narg=-x\n"));
}

TEST(HugePages, KeepsOtherTunablesAndCanBeTurnedOff) {
  if (kEmulated) GTEST_SKIP() << "no restart under qemu-user (see the first test)";
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
  EXPECT_THAT(
      run("env -u MIMIC_NO_HUGE_PAGES GLIBC_TUNABLES=glibc.malloc.check=0"),
      HasSubstr(std::string("tunables=glibc.malloc.check=0:") + mimic::kHeapTunables + "\n"));
  EXPECT_THAT(run("env GLIBC_TUNABLES=glibc.malloc.hugetlb=0"),
              HasSubstr("tunables=glibc.malloc.hugetlb=0\n"));  // already decided: left alone
#endif
  const std::string off = run("env -u GLIBC_TUNABLES MIMIC_NO_HUGE_PAGES=1");
  EXPECT_THAT(off, AllOf(HasSubstr("tunables=(unset)"), Not(HasSubstr("hugetlb"))));
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
  EXPECT_THAT(off, AllOf(HasSubstr("mmapped="),
                         Not(HasSubstr("mmapped=0\n"))));  // glibc's default: mmapped
#endif
}

}  // namespace
