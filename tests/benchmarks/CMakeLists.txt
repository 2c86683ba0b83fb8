# Google Benchmark suites, bench_<name> from <name>_benchmark.cpp, each with the libraries it
# uses and one main() (bench_main.cpp). Run them from a Release build (figures state machine and
# build).
if(NOT MIMIC_BUILD_BENCHMARKS)
  return()
endif()

# mimic_add_benchmark(NAME DEPS targets...)
function(mimic_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_executable(bench_${name} ${name}_benchmark.cpp bench_main.cpp)
  target_include_directories(bench_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(bench_${name} PRIVATE ${ARG_DEPS} mimic_core benchmark::benchmark
                                              mimic_warnings)
  target_compile_definitions(bench_${name} PRIVATE MIMIC_SAMPLES_DIR="${MIMIC_SAMPLES_DIR}")
endfunction()

mimic_add_benchmark(bake DEPS mimic_deform_bake mimic_geometry)
mimic_add_benchmark(blend DEPS mimic_deform_bake mimic_deform_runtime mimic_geometry)
mimic_add_benchmark(motion DEPS mimic_motion mimic_config)
mimic_add_benchmark(render DEPS mimic_deform_bake mimic_render mimic_display mimic_geometry)
mimic_add_benchmark(simulate DEPS mimic_simulate mimic_capture mimic_geometry)
mimic_add_benchmark(tracking DEPS mimic_tracking mimic_simulate mimic_capture mimic_geometry)
mimic_add_benchmark(solver DEPS mimic_deform_quality mimic_deform_bake mimic_deform_runtime
                                mimic_geometry)
# The daemon's benchmark runs mimicd under fakenect on recordings the host tool simulates.
if(TARGET mimicd AND MIMIC_HOST_TOOLS)
  mimic_add_benchmark(daemon DEPS)
  add_dependencies(bench_daemon mimicd mimic sample_caches)
  target_compile_definitions(bench_daemon PRIVATE
    MIMIC_BINARY_DIR="${CMAKE_BINARY_DIR}" MIMIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MIMIC_FAKENECT_DIR="${FREENECT_LIBDIR}/fakenect")
endif()
