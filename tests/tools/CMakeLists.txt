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

# SIGKILL at 20 points while mimic bake, mimic-bake (mimicd's), mimic simulate and mimic record
# (under fakenect) write: the old output intact or the new one whole.
if(MIMIC_HOST_TOOLS)
  mimic_add_test(test_kill_while_writing
    SOURCES kill_test.cpp
    DEPS mimic_capture mimic_core
    LABELS host
    TIMEOUT 600)
  add_dependencies(test_kill_while_writing mimic mimic-bake sample_caches)
  target_compile_definitions(test_kill_while_writing PRIVATE
    MIMIC_FAKENECT_DIR="${FREENECT_LIBDIR}/fakenect")
endif()
