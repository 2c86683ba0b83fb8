# libFuzzer targets (MIMIC_FUZZ: clang, with ASan + UBSan): the readers of every input kind.
# tests/fuzz/run configures this build, runs each target with its seed corpus (corpus/NAME) for
# a given time under a memory limit, and reports executions and coverage.
set(mimic_fuzz_targets
  "fuzz_mesh|mimic_import"
  "fuzz_config|mimic_config"
  "fuzz_cache|mimic_deform_runtime"
  "fuzz_dump|mimic_capture"
  "fuzz_bvh|mimic_simulate"
  "fuzz_truth_csv|mimic_simulate")
foreach(pair IN LISTS mimic_fuzz_targets)
  string(REPLACE "|" ";" pair ${pair})
  list(GET pair 0 name)
  list(GET pair 1 lib)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${lib} mimic_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
