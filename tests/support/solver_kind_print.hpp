#pragma once
// gtest prints a parameter in a test's name and messages; without this a SolverKind shows as its
// byte ("1-byte object <01>").
#include <ostream>

#include "firmware/deform/solver_kind.hpp"

namespace mimic::deform {

inline void PrintTo(SolverKind kind, std::ostream* os) {
  *os << solver_name(kind);
}

}  // namespace mimic::deform
