# The GLES 3.0 renderer (no EGL here: surfaces come from platform/display through surface.hpp).
# Of the deformation module it needs the blend skin alone (X = W R): the runtime.
mimic_add_library(mimic_render
  SOURCES renderer.cpp shaders.cpp framing.cpp skin_attributes.cpp normals.cpp image.cpp png.cpp
          image_compare.cpp frame_check.cpp overlay.cpp
  DEPS mimic_deform_runtime mimic_core Eigen3::Eigen PkgConfig::GLES PkgConfig::PNG fmt::fmt)
