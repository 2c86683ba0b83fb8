#pragma once
// What every `mimic` command gets from main rather than from its own code: every floating-point
// option must be finite, and every output goes where the output policy allows
// (core/file_policy.hpp): a regular file or a new path (a folder for folder outputs), never a
// device, a FIFO or one of the paths given as inputs on the same command line.
#include <CLI/CLI.hpp>

namespace mimic::tools {

// Marks an option as naming an output file, an output folder, or either (a value ending in '/'
// is a folder: `mimic render -o DIR/`). Returns `opt` for chaining.
CLI::Option* output_file(CLI::Option* opt);
CLI::Option* output_dir(CLI::Option* opt);
CLI::Option* output_file_or_dir(CLI::Option* opt);

// Called once on the whole app after every command registered: adds the finite-number check to
// every floating-point option and the output policy before any command's callback runs.
void apply_cli_policies(CLI::App& app);

// Applies the output policy to the parsed command line (from main's parse-complete callback,
// before any command runs); throws mimic::Error (ErrorKind::cannot_create) naming the output.
void check_outputs(CLI::App& app);

}  // namespace mimic::tools
