// mimic: the installer's host-side tool (bake, simulate, record, track, render, bench, check, ...).
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "firmware/core/error.hpp"
#include "firmware/core/huge_pages.hpp"
#include "firmware/core/log.hpp"

namespace mimic::tools {
#define MIMIC_COMMAND(name) void register_##name(CLI::App& app);
#include "commands.inc"
#undef MIMIC_COMMAND
}  // namespace mimic::tools

int main(int argc, char** argv) {
  mimic::restart_with_huge_page_heap(argv);  // returns only when no restart was needed
  CLI::App app{"mimic: bake characters, simulate and replay Kinect recordings, render, bench"};
  app.require_subcommand(1);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "Print debug messages");
  app.parse_complete_callback([&] {
    if (verbose) mimic::log::set_threshold(mimic::log::Level::debug);
  });
#define MIMIC_COMMAND(name) mimic::tools::register_##name(app);
#include "commands.inc"
#undef MIMIC_COMMAND
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const mimic::Error& e) {
    std::fprintf(stderr, "mimic: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mimic: internal error: %s\n", e.what());
    return 70;
  }
  return 0;
}
