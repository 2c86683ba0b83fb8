# Every dependency is a Debian package found here; nothing is vendored (toolchains/install-deps).
# Each is used by the module named beside it (docs/architecture.md's table says what links what).
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Spectra is header-only, but Debian's package config records the 64-bit build it was made on and
# refuses a 32-bit project (armhf). There the headers are taken as they are.
find_package(Spectra QUIET)
if(NOT Spectra_FOUND)
  find_path(SPECTRA_INCLUDE_DIR Spectra/SymGEigsShiftSolver.h)
  if(NOT SPECTRA_INCLUDE_DIR)
    message(FATAL_ERROR "Spectra not found: install libspectra-dev (toolchains/install-deps)")
  endif()
  add_library(Spectra::Spectra INTERFACE IMPORTED)
  target_include_directories(Spectra::Spectra INTERFACE ${SPECTRA_INCLUDE_DIR})
  target_link_libraries(Spectra::Spectra INTERFACE Eigen3::Eigen)
endif()
find_package(tomlplusplus REQUIRED)                                  # config
find_package(fmt REQUIRED)                                          # everything
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)        # deform (cache checksums)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)              # render, the mimic tool
pkg_check_modules(FREENECT REQUIRED IMPORTED_TARGET libfreenect)    # platform/kinect
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)       # platform/kinect (hot-plug)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)                 # platform/display
pkg_check_modules(GLES REQUIRED IMPORTED_TARGET glesv2)             # render, platform/display
pkg_check_modules(GBM REQUIRED IMPORTED_TARGET gbm)                 # platform/display (KMS)
pkg_check_modules(DRM REQUIRED IMPORTED_TARGET libdrm)              # platform/display (KMS)
# For the daemon (mimicd, issue 12): GPIO buttons and sd_notify / the journal.
pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiod)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
if(MIMIC_HOST_TOOLS)
  find_package(assimp REQUIRED)                                     # geometry/import
  find_package(CLI11 REQUIRED)                                      # the mimic tool
endif()
if(MIMIC_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(MIMIC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
