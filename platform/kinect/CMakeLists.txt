# platform/kinect: the libfreenect adapter behind capture::DepthSource (fakenect replays run the
# same code), with libusb hot-plug notification.
mimic_add_library(mimic_kinect
  SOURCES kinect_source.cpp usb_hotplug.cpp
  DEPS mimic_capture PkgConfig::FREENECT PkgConfig::LIBUSB Threads::Threads ${CMAKE_DL_LIBS})
# Its private state holds members of file-local types (-Wsubobject-linkage in a unity build).
set_source_files_properties(kinect_source.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
