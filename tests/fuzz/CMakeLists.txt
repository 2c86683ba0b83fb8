# libFuzzer targets (MIMIC_FUZZ: clang, with ASan + UBSan): the readers of every input kind.
# tests/fuzz/run configures this build, runs each target with its seed corpus (corpus/NAME) for
# a given time under a memory limit, and reports executions and coverage.
# Each links its reader's library alone (and what that needs), not the module around it: the
# build from nothing is what CI pays for (tests/run's fuzz phase), and the solver, the
# Laplacian, the simulator or the config's validation are no part of any reader.
set(mimic_fuzz_targets
  "fuzz_mesh|mimic_import"
  "fuzz_config|mimic_config_toml"
  "fuzz_cache|mimic_deform_cache"
  "fuzz_dump|mimic_capture_dump"
  "fuzz_bvh|mimic_simulate_files"
  "fuzz_truth_csv|mimic_simulate_files")
foreach(pair IN LISTS mimic_fuzz_targets)
  string(REPLACE "|" ";" pair ${pair})
  list(GET pair 0 name)
  list(GET pair 1 lib)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${lib} mimic_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
