#pragma once
// A bake run in its own process: mimic-bake (app/bake_main.cpp), started by mimicd when a
// character has no usable cache. The daemon keeps none of the bake's code or memory.
#include <filesystem>
#include <functional>
#include <string>

namespace mimic::app {

// Called with each phase's name as the bake reaches it. An exception it throws stops the child
// (SIGTERM, then waited for) and propagates; the child's atomic write leaves nothing behind.
using BakePhase = std::function<void(const std::string& phase)>;

// Bakes `mesh` into `out`; `out`'s folder must exist.
using Baker = std::function<void(const std::filesystem::path& mesh,
                                 const std::filesystem::path& out, const BakePhase& phase)>;

// A Baker that runs `program` (mimic-bake) as `program MESH OUT`, reading its phases from its
// stdout and, when it fails, its reason from its stderr (both read with a limit). Throws
// mimic::Error naming the program and the reason when it cannot be started, is killed by a
// signal, or exits with another status than 0.
Baker bake_program(const std::filesystem::path& program);

// Where mimicd's mimic-bake is: beside the running program (the build tree), else the package's
// libexec folder beside its bin folder (/usr/bin/mimicd -> /usr/libexec/mimic/mimic-bake).
std::filesystem::path default_bake_program();

}  // namespace mimic::app
