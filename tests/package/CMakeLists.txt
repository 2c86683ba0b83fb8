# What the package ships. The sample caches baked on the build host load on every build's
# architecture (the cross presets run this under qemu-user). The .deb (target `deb`) as an
# installer gets it: its files and control data, and an install, reinstall, remove and purge in a
# scratch root (dpkg --root, chrootless maintainer scripts).
mimic_add_test(test_sample_caches
  SOURCES sample_caches_test.cpp
  DEPS mimic_deform_runtime)
add_dependencies(test_sample_caches sample_caches)

mimic_add_test(test_package
  SOURCES package_test.cpp
  TIMEOUT 300)
add_dependencies(test_package deb)
# GCC 12 at the sanitizers' -O1 warns of a maybe-uninitialized value inside libstdc++'s <regex>
# (not in this code), and the warning is an error there.
if(MIMIC_SANITIZE OR MIMIC_SANITIZE_THREAD)
  target_compile_options(test_package PRIVATE -Wno-maybe-uninitialized)
endif()
target_compile_definitions(test_package PRIVATE
  MIMIC_DEB="${MIMIC_DEB}" MIMIC_DEB_ARCH="${mimic_deb_arch}")
