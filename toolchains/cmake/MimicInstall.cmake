# Installation layout and .deb packaging (CPack DEB generator).
include(GNUInstallDirs)
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME mimic)
set(CPACK_PACKAGE_CONTACT "mimic developers <mimic@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Kinect-driven mesh animation kiosk firmware")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
include(CPack)

# udev rules for the Kinect and the GPIO chips (systemd/udev); the units come with mimicd.
install(FILES ${PROJECT_SOURCE_DIR}/systemd/udev/70-mimic.rules
        DESTINATION lib/udev/rules.d COMPONENT appliance)
