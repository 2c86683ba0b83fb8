# Google Benchmark suites: each <name>_benchmark.cpp becomes bench_<name>, linked with every
# module library that exists, with one main() (bench_main.cpp). Run them from a Release build
# (figures state machine and build).
if(NOT MIMIC_BUILD_BENCHMARKS)
  return()
endif()
file(GLOB benchmark_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp)
# The daemon's benchmark runs mimicd under fakenect on recordings the host tool simulates.
if(NOT (TARGET mimicd AND TARGET mimic AND EXISTS ${FREENECT_LIBDIR}/fakenect/libfreenect.so))
  list(FILTER benchmark_sources EXCLUDE REGEX "daemon_benchmark[.]cpp$")
endif()
foreach(src IN LISTS benchmark_sources)
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "_benchmark$" "" name ${stem})
  add_executable(bench_${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/bench_main.cpp)
  target_include_directories(bench_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(bench_${name} PRIVATE benchmark::benchmark mimic_warnings)
  foreach(lib mimic_core mimic_geometry mimic_import mimic_deform_base mimic_deform mimic_render mimic_display)
    if(TARGET ${lib})
      target_link_libraries(bench_${name} PRIVATE ${lib})
    endif()
  endforeach()
  target_compile_definitions(bench_${name} PRIVATE MIMIC_SAMPLES_DIR="${MIMIC_SAMPLES_DIR}")
endforeach()
if(TARGET bench_motion)
  target_link_libraries(bench_motion PRIVATE mimic_motion mimic_config)
endif()
if(TARGET bench_daemon)
  add_dependencies(bench_daemon mimicd mimic sample_caches)
  target_compile_definitions(bench_daemon PRIVATE
    MIMIC_BINARY_DIR="${CMAKE_BINARY_DIR}" MIMIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MIMIC_FAKENECT_DIR="${FREENECT_LIBDIR}/fakenect")
endif()
