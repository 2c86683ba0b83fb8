# Display platforms behind render::Surface: EGL surfaceless offscreen (tests, tools, the demo)
# and EGL on GBM/KMS (the board).
mimic_add_library(mimic_display
  SOURCES egl_context.cpp offscreen_surface.cpp kms_surface.cpp
  DEPS mimic_render mimic_core PkgConfig::EGL PkgConfig::GLES PkgConfig::GBM PkgConfig::DRM
       fmt::fmt)
# Its private state holds members of file-local types (-Wsubobject-linkage in a unity build).
set_source_files_properties(kms_surface.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
