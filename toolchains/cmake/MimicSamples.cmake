# The `samples` target (part of ALL): the sample characters in ${CMAKE_BINARY_DIR}/samples/meshes,
# fetched from Debian's libcgal-demo by toolchains/fetch-samples, plus armadillo-fine.off (one Loop
# subdivision step of armadillo.off, about 104k vertices) made by `mimic mesh subdivide` for scale
# tests and benchmarks, and the simulator's human bodies converted from assimp-testmodels.
set(MIMIC_SAMPLES_OUT ${CMAKE_BINARY_DIR}/samples)
add_custom_command(
  OUTPUT ${MIMIC_SAMPLES_OUT}/meshes/.fetched
  COMMAND ${PROJECT_SOURCE_DIR}/toolchains/fetch-samples ${MIMIC_SAMPLES_OUT} ${CMAKE_BINARY_DIR}/_downloads
  DEPENDS ${PROJECT_SOURCE_DIR}/toolchains/fetch-samples
  COMMENT "Fetching the sample meshes (libcgal-demo)"
  VERBATIM)
set(samples_outputs ${MIMIC_SAMPLES_OUT}/meshes/.fetched)
if(MIMIC_HOST_TOOLS)
  add_custom_command(
    OUTPUT ${MIMIC_SAMPLES_OUT}/meshes/armadillo-fine.off
    COMMAND mimic mesh subdivide ${MIMIC_SAMPLES_OUT}/meshes/armadillo.off
            -o ${MIMIC_SAMPLES_OUT}/meshes/armadillo-fine.off
    DEPENDS ${MIMIC_SAMPLES_OUT}/meshes/.fetched
    COMMENT "Subdividing armadillo.off into armadillo-fine.off"
    VERBATIM)
  list(APPEND samples_outputs ${MIMIC_SAMPLES_OUT}/meshes/armadillo-fine.off)
  # The simulator's other human bodies, from Debian's assimp-testmodels (installed with the build's
  # dependencies): human.off from Collada/human.zae, human-blend.off from BLEND/HUMAN.blend.
  set(assimp_models /usr/share/assimp/models)
  foreach(pair "human.off|Collada/human.zae" "human-blend.off|BLEND/HUMAN.blend")
    string(REPLACE "|" ";" pair ${pair})
    list(GET pair 0 out)
    list(GET pair 1 in)
    add_custom_command(
      OUTPUT ${MIMIC_SAMPLES_OUT}/meshes/${out}
      COMMAND mimic mesh convert ${assimp_models}/${in} --parts -o ${MIMIC_SAMPLES_OUT}/meshes/${out}
      DEPENDS ${MIMIC_SAMPLES_OUT}/meshes/.fetched ${assimp_models}/${in}
      COMMENT "Converting assimp-testmodels' ${in} into ${out}"
      VERBATIM)
    list(APPEND samples_outputs ${MIMIC_SAMPLES_OUT}/meshes/${out})
  endforeach()
endif()
add_custom_target(samples ALL DEPENDS ${samples_outputs})
# The fetched meshes alone (no tool runs): what a test needs that only reads them, in builds whose
# own tool should not make the rest (the tsan preset's mimic is built with ThreadSanitizer).
add_custom_target(sample_meshes DEPENDS ${MIMIC_SAMPLES_OUT}/meshes/.fetched)
