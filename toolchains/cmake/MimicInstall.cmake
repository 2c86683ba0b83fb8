# Installation layout and the .deb (CPack's DEB generator): `cmake --build --preset P --target
# package` makes build/P/mimic_<version>_<arch>.deb for the host (amd64) or a cross preset (arm64,
# armhf). The package holds the kiosk: mimicd, its unit, udev rules, sysusers and tmpfiles, the
# appliance config in /etc/mimic (conffiles), and the sample characters with caches baked on the
# build host, so a board shows a character on first boot without a network. Its maintainer scripts
# (toolchains/debian) make the user and state folder, then enable and start the unit.
include(GNUInstallDirs)

# The sample characters the shipped configs/mimic.toml names.
set(MIMIC_PACKAGE_CHARACTERS armadillo man cow diplodocus)
set(MIMIC_PACKAGE_PRESETS
    armadillo-mirror armadillo-puppet man-mirror man-puppet cow-pegasus cow-nod diplodocus-pegasus
    diplodocus-neck)

# ---- caches baked on the build host ---------------------------------------------------------
# Caches are little-endian with a checksum a section and are checked at load, so one baked here
# loads on arm64 and armhf (tests/package checks that under qemu). A cross build has no host tool
# of its own: it uses a host build's (MIMIC_HOST_MIMIC, by default the release preset's).
if(TARGET mimic)
  set(mimic_bake_tool $<TARGET_FILE:mimic>)
  set(mimic_bake_depends mimic)
else()
  set(MIMIC_HOST_MIMIC ${PROJECT_SOURCE_DIR}/build/release/firmware/tools/mimic CACHE FILEPATH
      "A host build's mimic tool, to bake the packaged caches on a cross build")
  set(mimic_bake_tool ${MIMIC_HOST_MIMIC})
  set(mimic_bake_depends ${MIMIC_HOST_MIMIC})
endif()
set(MIMIC_SAMPLE_CACHES_DIR ${MIMIC_SAMPLES_OUT}/caches)
set(sample_caches)
foreach(name IN LISTS MIMIC_PACKAGE_CHARACTERS)
  add_custom_command(
    OUTPUT ${MIMIC_SAMPLE_CACHES_DIR}/${name}.cache
    COMMAND ${mimic_bake_tool} bake ${MIMIC_SAMPLES_OUT}/meshes/${name}.off
            -o ${MIMIC_SAMPLE_CACHES_DIR}/${name}.cache
    DEPENDS ${MIMIC_SAMPLES_OUT}/meshes/.fetched ${mimic_bake_depends}
    COMMENT "Baking the sample cache ${name}.cache"
    VERBATIM)
  list(APPEND sample_caches ${MIMIC_SAMPLE_CACHES_DIR}/${name}.cache)
endforeach()
# Part of ALL when this build can bake; a cross build without a host tool says so when packaging.
if(TARGET mimic OR EXISTS ${MIMIC_HOST_MIMIC})
  add_custom_target(sample_caches ALL DEPENDS ${sample_caches})
else()
  message(STATUS "No host mimic tool at ${MIMIC_HOST_MIMIC}: build the release preset first to "
                 "package baked caches (or set MIMIC_HOST_MIMIC)")
  add_custom_target(sample_caches DEPENDS ${sample_caches})
endif()

# ---- what is installed where ----------------------------------------------------------------
# Absolute system paths (the unit, udev, sysusers, tmpfiles, /etc) whatever the prefix: the .deb
# installs to /usr.
set(mimic_datadir ${CMAKE_INSTALL_DATADIR}/mimic)
install(FILES ${PROJECT_SOURCE_DIR}/systemd/udev/70-mimic.rules
        DESTINATION lib/udev/rules.d COMPONENT appliance)
install(FILES ${PROJECT_SOURCE_DIR}/systemd/system/mimicd.service
        DESTINATION lib/systemd/system COMPONENT appliance)
install(FILES ${PROJECT_SOURCE_DIR}/systemd/sysusers/mimic.conf
        DESTINATION lib/sysusers.d COMPONENT appliance)
install(FILES ${PROJECT_SOURCE_DIR}/systemd/tmpfiles/mimic.conf
        DESTINATION lib/tmpfiles.d COMPONENT appliance)
install(FILES ${PROJECT_SOURCE_DIR}/systemd/modules-load/mimic.conf
        DESTINATION lib/modules-load.d COMPONENT appliance)
# The configuration tree as configs/ has it, so its relative paths hold; all of it conffiles.
set(mimic_conffiles /etc/mimic/mimic.toml)
install(FILES ${PROJECT_SOURCE_DIR}/configs/mimic.toml DESTINATION /etc/mimic COMPONENT appliance)
foreach(name IN LISTS MIMIC_PACKAGE_CHARACTERS)
  install(FILES ${PROJECT_SOURCE_DIR}/configs/characters/${name}.toml
          DESTINATION /etc/mimic/characters COMPONENT appliance)
  list(APPEND mimic_conffiles /etc/mimic/characters/${name}.toml)
  install(FILES ${MIMIC_SAMPLES_OUT}/meshes/${name}.off
          DESTINATION ${mimic_datadir}/samples/meshes COMPONENT appliance)
  install(FILES ${MIMIC_SAMPLE_CACHES_DIR}/${name}.cache
          DESTINATION ${mimic_datadir}/samples/caches COMPONENT appliance)
endforeach()
foreach(name IN LISTS MIMIC_PACKAGE_PRESETS)
  install(FILES ${PROJECT_SOURCE_DIR}/configs/presets/${name}.toml
          DESTINATION /etc/mimic/presets COMPONENT appliance)
  list(APPEND mimic_conffiles /etc/mimic/presets/${name}.toml)
endforeach()
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}
        COMPONENT appliance)
install(FILES ${PROJECT_SOURCE_DIR}/configs/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}
        COMPONENT appliance RENAME configs.md)
if(TARGET mimicd)
  install(TARGETS mimicd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT appliance)
  install(TARGETS mimic-bake RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/mimic
          COMPONENT appliance)
endif()

# ---- the .deb -------------------------------------------------------------------------------
list(JOIN mimic_conffiles "\n" mimic_conffiles_text)
file(WRITE ${CMAKE_BINARY_DIR}/debian/conffiles "${mimic_conffiles_text}\n")
foreach(script postinst prerm postrm)
  configure_file(${PROJECT_SOURCE_DIR}/toolchains/debian/${script}
                 ${CMAKE_BINARY_DIR}/debian/${script} COPYONLY)
endforeach()

# The Debian architecture of the build: the host's, or the cross toolchain's.
if(CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
  set(mimic_deb_arch arm64)
elseif(CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR MATCHES "^arm")
  set(mimic_deb_arch armhf)
else()
  execute_process(COMMAND dpkg --print-architecture OUTPUT_VARIABLE mimic_deb_arch
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME mimic)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "mimic developers <mimic@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Kinect-driven mesh animation kiosk firmware")
set(CPACK_PACKAGE_DESCRIPTION
    "mimicd animates a character mesh with the motion of the visitor in front of a Kinect v1 \
and shows it full screen (GBM/KMS). Buttons on GPIO lines switch character and mapping.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
# The kiosk's component only (the host tool `mimic` is the installer's, not the board's).
set(CPACK_INSTALL_CMAKE_PROJECTS "${CMAKE_BINARY_DIR};mimic;appliance;/")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${mimic_deb_arch})
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# Libraries from dpkg-shlibdeps; what the scripts and the display need beside them: sysusers and
# tmpfiles (systemd), deb-systemd-helper (init-system-helpers), Mesa's EGL and DRI drivers (the
# libraries alone draw nothing).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd, init-system-helpers, udev, libegl-mesa0, libgl1-mesa-dri")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMAKE_BINARY_DIR}/debian/conffiles ${CMAKE_BINARY_DIR}/debian/postinst
    ${CMAKE_BINARY_DIR}/debian/prerm ${CMAKE_BINARY_DIR}/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)

# `cmake --build --preset P --target deb`: the package in build/P/package/, made again when what
# it holds changed (tests/package installs it into a scratch root).
set(MIMIC_DEB ${CMAKE_BINARY_DIR}/package/mimic_${PROJECT_VERSION}_${mimic_deb_arch}.deb)
set(mimic_deb_inputs
    ${PROJECT_SOURCE_DIR}/systemd/udev/70-mimic.rules ${PROJECT_SOURCE_DIR}/systemd/system/mimicd.service
    ${PROJECT_SOURCE_DIR}/systemd/sysusers/mimic.conf ${PROJECT_SOURCE_DIR}/systemd/tmpfiles/mimic.conf
    ${PROJECT_SOURCE_DIR}/configs/mimic.toml ${PROJECT_SOURCE_DIR}/README.md
    ${PROJECT_SOURCE_DIR}/configs/README.md ${PROJECT_SOURCE_DIR}/toolchains/debian/postinst
    ${PROJECT_SOURCE_DIR}/toolchains/debian/prerm ${PROJECT_SOURCE_DIR}/toolchains/debian/postrm)
foreach(name IN LISTS MIMIC_PACKAGE_CHARACTERS)
  list(APPEND mimic_deb_inputs ${PROJECT_SOURCE_DIR}/configs/characters/${name}.toml)
endforeach()
foreach(name IN LISTS MIMIC_PACKAGE_PRESETS)
  list(APPEND mimic_deb_inputs ${PROJECT_SOURCE_DIR}/configs/presets/${name}.toml)
endforeach()
if(TARGET mimicd)
  list(APPEND mimic_deb_inputs mimicd)
endif()
add_custom_command(
  OUTPUT ${MIMIC_DEB}
  COMMAND ${CMAKE_CPACK_COMMAND} -G DEB --config ${CMAKE_BINARY_DIR}/CPackConfig.cmake
          -B ${CMAKE_BINARY_DIR}/package
  DEPENDS ${mimic_deb_inputs} ${sample_caches} ${CMAKE_BINARY_DIR}/CPackConfig.cmake
  COMMENT "Packaging ${MIMIC_DEB}"
  VERBATIM)
add_custom_target(deb DEPENDS ${MIMIC_DEB})
