# mimic_config: the character, preset and appliance configuration (config.hpp), its one TOML
# reader (config.cpp: the only unit that includes toml++), handle regions and `mimic check`'s
# validation.
mimic_add_library(mimic_config
  SOURCES config.cpp handle_regions.cpp toml_limits.cpp validate.cpp
  DEPS mimic_capture mimic_geometry mimic_core Eigen3::Eigen fmt::fmt tomlplusplus::tomlplusplus)
# Where ${MIMIC_SAMPLES} points when the environment does not say: the build tree's samples/
# for a host build (what the fetch fills), the installed data dir otherwise.
if(MIMIC_HOST_TOOLS)
  target_compile_definitions(mimic_config PRIVATE MIMIC_DEFAULT_SAMPLES_DIR="${CMAKE_BINARY_DIR}/samples")
else()
  target_compile_definitions(mimic_config PRIVATE
    MIMIC_DEFAULT_SAMPLES_DIR="${CMAKE_INSTALL_FULL_DATADIR}/mimic/samples")
endif()
