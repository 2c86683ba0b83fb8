// The pre-scan that bounds TOML nesting before toml++ recurses (config/toml_limits.hpp).
#include "firmware/config/toml_limits.hpp"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "firmware/core/error.hpp"

namespace mimic::config {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::string& text) {
  try {
    check_toml_limits(text, "f.toml");
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(TomlLimits, AcceptsWhatRealConfigsHold) {
  EXPECT_EQ(error_of("a.b.c = 1.5\n[x.y]\nz = [[1, 2], [3.25, 4]]\nt = {a = {b = 1}}\n"
                     "[[buttons.button]]\nline = 17\nd = 1979-05-27T07:32:00.999\n"),
            "(accepted)");
  // Dots and brackets inside strings and comments are text, not structure.
  EXPECT_EQ(error_of("s = \"" + std::string(1000, '.') + std::string(1000, '[') + "\"\n# " +
                     std::string(1000, '{') + "\nm = '''\n" + std::string(1000, '.') + "'''\n" +
                     "e = \"a\\\"[[[[\"\n"),
            "(accepted)");
}

TEST(TomlLimits, RefusesDeepNestingAndLongDottedKeysNamingTheLine) {
  std::string dotted = "a";
  for (int i = 0; i < 40; ++i) dotted += ".a";
  EXPECT_THAT(error_of("x = 1\n" + dotted + " = 1\n"),
              HasSubstr("f.toml:2: a dotted key of more than 32 parts"));
  EXPECT_THAT(error_of("[" + dotted + "]\n"), HasSubstr("f.toml:1: a dotted key"));
  EXPECT_THAT(error_of("x = " + std::string(33, '[')),
              HasSubstr("f.toml:1: arrays or tables nested more than 32 deep"));
  std::string inline_tables = "x = ";
  for (int i = 0; i < 33; ++i) inline_tables += "{a = ";
  EXPECT_THAT(error_of(inline_tables), HasSubstr("nested more than 32 deep"));
  // At the limit: accepted (toml++ then says what else is wrong).
  EXPECT_EQ(error_of("x = " + std::string(32, '[') + std::string(32, ']') + "\n"), "(accepted)");
}

}  // namespace
}  // namespace mimic::config
