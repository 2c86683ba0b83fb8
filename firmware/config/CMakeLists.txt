# mimic_config: the character, preset and appliance configuration (config.hpp), its one TOML
# reader (config.cpp: the only unit that includes toml++), handle regions and `mimic check`'s
# validation.
# mimic_config_toml is the types and the reader alone (what the config's fuzz target links);
# mimic_config adds handle regions and the validation, which need geometry and capture.
mimic_add_library(mimic_config_toml
  SOURCES config.cpp toml_limits.cpp
  DEPS mimic_core Eigen3::Eigen fmt::fmt tomlplusplus::tomlplusplus)
mimic_add_library(mimic_config
  SOURCES handle_regions.cpp validate.cpp
  DEPS mimic_config_toml mimic_capture mimic_geometry mimic_core Eigen3::Eigen fmt::fmt)
# Where ${MIMIC_SAMPLES} points when the environment does not say: the build tree's samples/
# for a host build (what the fetch fills), the installed data dir otherwise.
if(MIMIC_HOST_TOOLS)
  target_compile_definitions(mimic_config_toml PRIVATE MIMIC_DEFAULT_SAMPLES_DIR="${CMAKE_BINARY_DIR}/samples")
else()
  target_compile_definitions(mimic_config_toml PRIVATE
    MIMIC_DEFAULT_SAMPLES_DIR="${CMAKE_INSTALL_FULL_DATADIR}/mimic/samples")
endif()
