// mimic: the installer's host-side tool (bake, simulate, record, track, render, bench, check, ...).
#include <cstdio>
#include <exception>
#include <new>

#include <CLI/CLI.hpp>

#include "firmware/core/error.hpp"
#include "firmware/core/huge_pages.hpp"
#include "firmware/core/log.hpp"
#include "firmware/tools/cli_policy.hpp"

namespace mimic::tools {
#define MIMIC_COMMAND(name) void register_##name(CLI::App& app);
#include "commands.inc"
#undef MIMIC_COMMAND
}  // namespace mimic::tools

namespace {

constexpr const char* kExitStatusHelp =
    "\nExit status (sysexits.h):\n"
    "  0   success\n"
    "  64  a wrong command line (an unknown option, a number out of range or not finite)\n"
    "  65  bad data in an input (or `mimic check` found problems)\n"
    "  66  an input missing, unreadable or not a regular file\n"
    "  73  an output that may not be written (a device, a FIFO, an input, a missing folder)\n"
    "  74  a read or write failed, or the disk lacks the space\n"
    "  70  an internal error (a bug: please report it)\n";

}  // namespace

int main(int argc, char** argv) {
  mimic::restart_with_huge_page_heap(argv);  // returns only when no restart was needed
  CLI::App app{"mimic: bake characters, simulate and replay Kinect recordings, render, bench"};
  app.require_subcommand(1);
  app.footer(kExitStatusHelp);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "Print debug messages");
  app.parse_complete_callback([&] {
    if (verbose) mimic::log::set_threshold(mimic::log::Level::debug);
    mimic::tools::check_outputs(app);
  });
#define MIMIC_COMMAND(name) mimic::tools::register_##name(app);
#include "commands.inc"
#undef MIMIC_COMMAND
  mimic::tools::apply_cli_policies(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints CLI11's message naming the option
    return static_cast<int>(mimic::ErrorKind::usage);
  } catch (const mimic::Error& e) {
    std::fprintf(stderr, "mimic: %s\n", e.what());
    return e.exit_status();
  } catch (const std::bad_alloc&) {
    // Every reader bounds what it allocates by its input's size, so this is a bug, not a user's
    // mistake; the readers that can meet it name their file themselves.
    std::fprintf(stderr, "mimic: internal error: out of memory\n");
    return 70;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mimic: internal error: %s\n", e.what());
    return 70;
  }
  return 0;
}
