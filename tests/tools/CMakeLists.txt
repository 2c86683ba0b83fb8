# The host tool fed bad input as a hostile or careless user would: a table of inputs for every
# reader and command, each row run as a child process (exit status, message, peak memory, nothing
# written). Needs the `mimic` binary and the build's sample meshes (simulate's body).
if(MIMIC_HOST_TOOLS)
  mimic_add_test(test_bad_input
    SOURCES bad_input_test.cpp
    DEPS mimic_core fmt::fmt
    LABELS host
    TIMEOUT 600)  # about 200 runs of the tool: minutes on a loaded 2-core machine
  add_dependencies(test_bad_input mimic)
endif()
