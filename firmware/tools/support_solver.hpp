#pragma once
// The --solver option of the commands that run the solver: its names parsed once, where they
// enter, into the type the solver takes (CLI11 maps the name and refuses any other).
#include <map>
#include <string>

#include "firmware/deform/solver_kind.hpp"

namespace mimic::tools {

inline std::map<std::string, deform::SolverKind> solver_kind_names() {
  std::map<std::string, deform::SolverKind> kinds;
  for (const deform::SolverKind kind : {deform::SolverKind::paper, deform::SolverKind::arap})
    kinds.emplace(std::string(deform::solver_name(kind)), kind);
  return kinds;
}

}  // namespace mimic::tools
