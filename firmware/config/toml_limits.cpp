#include "firmware/config/toml_limits.hpp"

#include <fmt/format.h>

#include "firmware/core/error.hpp"

namespace mimic::config {

void check_toml_limits(std::string_view text, const std::string& where, const TomlLimits& limits) {
  int line = 1, nesting = 0, segments = 1;
  auto fail = [&](const std::string& what) {
    return Error(fmt::format("{}:{}: {}", where, line, what));
  };
  std::size_t i = 0;
  const std::size_t n = text.size();
  // Skips a string starting at text[i] (a quote), leaving i after its closing quote.
  auto skip_string = [&] {
    const char q = text[i];
    const bool multi = text.substr(i, 3) == std::string_view(q == '"' ? "\"\"\"" : "'''");
    i += multi ? 3 : 1;
    while (i < n) {
      const char c = text[i];
      if (c == '\n') {
        if (!multi) return;  // an unterminated string: toml++ reports it
        ++line;
      }
      if (c == '\\' && q == '"') {
        i += 2;
        continue;
      }
      if (c == q &&
          (!multi || text.substr(i, 3) == std::string_view(q == '"' ? "\"\"\"" : "'''"))) {
        i += multi ? 3 : 1;
        return;
      }
      ++i;
    }
  };
  while (i < n) {
    const char c = text[i];
    switch (c) {
      case '"':
      case '\'':
        skip_string();
        continue;
      case '#':
        while (i < n && text[i] != '\n') ++i;
        continue;
      case '\n':
        ++line;
        segments = 1;
        break;
      case '[':
      case '{':
        if (++nesting > limits.max_nesting)
          throw fail(fmt::format("arrays or tables nested more than {} deep", limits.max_nesting));
        segments = 1;
        break;
      case ']':
      case '}':
        if (nesting > 0) --nesting;
        segments = 1;
        break;
      case '=':
      case ',':
        segments = 1;
        break;
      case '.':
        if (++segments > limits.max_key_segments)
          throw fail(fmt::format("a dotted key of more than {} parts", limits.max_key_segments));
        break;
      default:
        break;
    }
    ++i;
  }
}

}  // namespace mimic::config
