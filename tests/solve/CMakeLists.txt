# Solver tests: the quality measures, the full ARAP reference, the reduced solvers on a small
# generated mesh (fast), and the quality against ARAP on the sample characters (slow; skipped
# with a message when <build>/samples/meshes is absent).
add_library(mimic_solve_test_meshes STATIC test_meshes.cpp)
target_link_libraries(mimic_solve_test_meshes PUBLIC mimic_geometry PRIVATE mimic_warnings)
target_include_directories(mimic_solve_test_meshes PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(mimic_solve_test_meshes PRIVATE MIMIC_SAMPLES_DIR="${MIMIC_SAMPLES_DIR}")

mimic_add_test(test_solve
  SOURCES quality_test.cpp arap_reference_test.cpp solver_data_test.cpp solver_test.cpp
          dense_product_test.cpp
  DEPS mimic_deform_quality mimic_deform_bake mimic_deform_runtime mimic_solve_test_meshes)

mimic_add_test(test_solve_quality
  SOURCES solver_quality_test.cpp
  DEPS mimic_deform_quality mimic_deform_bake mimic_deform_runtime mimic_solve_test_meshes
  LABELS slow TIMEOUT 3600)
