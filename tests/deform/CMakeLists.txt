# The reduced space and its cache (the bake and the loader); the solvers' tests are in tests/solve.
mimic_add_test(test_deform_space
  SOURCES blend_test.cpp eigenfields_test.cpp isolines_test.cpp reduced_space_test.cpp cache_test.cpp
          split_ldlt_test.cpp
  DEPS mimic_deform_bake mimic_deform_runtime)
