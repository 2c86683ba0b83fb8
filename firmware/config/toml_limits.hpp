#pragma once
// Bounds checked on TOML text before toml++ parses it: toml++ recurses once per nested array or
// inline table and once per segment of a dotted key, so a few kilobytes of "[[[[..." or
// "a.a.a.a...= 1" would overflow the stack inside the library. A cheap linear pre-scan refuses
// such text with a message naming the line.
#include <string>
#include <string_view>

namespace mimic::config {

struct TomlLimits {
  int max_nesting = 32;       // arrays and inline tables open at once ([[x]] headers count 2)
  int max_key_segments = 32;  // segments of one dotted key ("a.b.c" has 3)
};

// Throws mimic::Error "where:line: ..." when `text` nests deeper or has a longer dotted key than
// `limits` allow. Strings and comments are skipped as TOML defines them; text that is not valid
// TOML otherwise is left for toml++ to describe.
void check_toml_limits(std::string_view text, const std::string& where,
                       const TomlLimits& limits = {});

}  // namespace mimic::config
