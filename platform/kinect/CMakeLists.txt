# platform/kinect: the libfreenect adapter behind capture::DepthSource (fakenect replays run the
# same code), with libusb hot-plug notification.
mimic_add_library(mimic_kinect
  SOURCES kinect_source.cpp usb_hotplug.cpp
  DEPS mimic_capture PkgConfig::FREENECT PkgConfig::LIBUSB Threads::Threads ${CMAKE_DL_LIBS})
# platform/ is configured after firmware/tools: hand the adapter to the tool from here.
if(TARGET mimic)
  target_link_libraries(mimic PRIVATE mimic_kinect)
endif()
