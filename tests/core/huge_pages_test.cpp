// restart_with_huge_page_heap (firmware/core/huge_pages.hpp): the restarted program has the
// tunable, its own arguments, and any tunable it was given; the restart can be refused.
#include <cstdio>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

using ::testing::HasSubstr;
using ::testing::Not;

namespace {

std::string run(const std::string& environment) {
  const std::string command = environment + " " + HUGE_PAGES_CHILD + " 'two words' -x 2>&1";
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
#if defined(__SANITIZE_ADDRESS__)
  EXPECT_THAT(out, HasSubstr("tunables=(unset)"));  // the sanitizer's allocator: no restart
#else
  EXPECT_THAT(out, HasSubstr("tunables=glibc.malloc.hugetlb=1\n"));
#endif
  EXPECT_THAT(out, HasSubstr("arg=two words\narg=-x\n"));
}

TEST(HugePages, KeepsOtherTunablesAndCanBeTurnedOff) {
#if !defined(__SANITIZE_ADDRESS__)
  EXPECT_THAT(run("env -u MIMIC_NO_HUGE_PAGES GLIBC_TUNABLES=glibc.malloc.check=0"),
              HasSubstr("tunables=glibc.malloc.check=0:glibc.malloc.hugetlb=1\n"));
  EXPECT_THAT(run("env GLIBC_TUNABLES=glibc.malloc.hugetlb=0"),
              HasSubstr("tunables=glibc.malloc.hugetlb=0\n"));  // already decided: left alone
#endif
  EXPECT_THAT(run("env -u GLIBC_TUNABLES MIMIC_NO_HUGE_PAGES=1"),
              AllOf(HasSubstr("tunables=(unset)"), Not(HasSubstr("hugetlb"))));
}

}  // namespace
