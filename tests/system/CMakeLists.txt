# tests/system: the board emulated whole under QEMU (tests/system/run, by hand: README). Here only
# the tests of its host-side tools (picture measures, replay pacing, config reading), which need
# no emulator; label "host": they run the host's Python, not the build's target.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME system_host_tools
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/host_tools_test.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(system_host_tools PROPERTIES LABELS host TIMEOUT 120)
