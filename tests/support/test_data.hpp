#pragma once
// Tests that need data the test cannot make itself (the team's recordings in ../shared/data,
// Debian's assimp-testmodels, the sample meshes the build fetches) go without it, saying why:
//
//   if (!std::filesystem::exists(dir / "INDEX.txt"))
//     MIMIC_WITHOUT_TEST_DATA() << "shared data absent: " << dir;
//
// In a fresh clone that is a skip (tests/run lists every skip and its reason at the end). Where
// the data must be there, a checkout with ../shared beside it (CI), the build is configured with
// MIMIC_REQUIRE_TEST_DATA on (its default there) and the same line fails the test instead: CI
// never passes on a test it did not run.
#include <gtest/gtest.h>

#if MIMIC_REQUIRE_TEST_DATA
#define MIMIC_WITHOUT_TEST_DATA()                                                         \
  FAIL() << "test data missing, and this checkout requires it (MIMIC_REQUIRE_TEST_DATA: " \
            "../shared is beside it): "
#else
#define MIMIC_WITHOUT_TEST_DATA() GTEST_SKIP() << "for want of test data: "
#endif
