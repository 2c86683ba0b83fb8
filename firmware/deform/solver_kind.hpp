#pragma once
// Which precomputed sections the reduced solver runs on (solver.hpp): the one choice a user makes
// about the solver, parsed once where it enters (the appliance config, a command line) and passed
// on as this type. Header-only, so that the config reader names it without linking the solver.
#include <cstdint>
#include <optional>
#include <string_view>

namespace mimic::deform {

enum class SolverKind : std::uint8_t {
  paper,  // Eq. 8-9 as written: Laplacian coordinates rotated per isovalue
  arap,   // the ARAP energy in the same reduced space, rotations on geodesic clusters (default)
};

inline constexpr SolverKind kDefaultSolver = SolverKind::arap;

// "paper", "arap" (the cache's section names, solver.<name>.*).
constexpr std::string_view solver_name(SolverKind kind) {
  return kind == SolverKind::paper ? "paper" : "arap";
}

// The kind named `name`, or nullopt: the caller reports where the name came from.
constexpr std::optional<SolverKind> parse_solver_kind(std::string_view name) {
  if (name == "paper") return SolverKind::paper;
  if (name == "arap") return SolverKind::arap;
  return std::nullopt;
}

// A frame's local/global iterations when SolverOptions leaves them at 0: paper 8 (the paper's "a
// few"), arap 16 (it converges further along a motion with more; bench_solver has the cost).
constexpr int default_iterations(SolverKind kind) {
  return kind == SolverKind::arap ? 16 : 8;
}

}  // namespace mimic::deform
