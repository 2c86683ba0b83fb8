# capture: what a depth frame is, the Kinect v1 sensor model, the depth-source seam, and fakenect
# dumps read/written without libfreenect (the libfreenect adapter lives in platform/kinect).
# The dump format alone (reading, validating, writing) is mimic_capture_dump, which mimic_capture
# links: the dump's fuzz target links it without the rest.
mimic_add_library(mimic_capture_dump
  SOURCES fakenect_dump.cpp
  DEPS mimic_core Eigen3::Eigen fmt::fmt)
mimic_add_library(mimic_capture
  SOURCES sensor_model.cpp dump_source.cpp record.cpp depth_statistics.cpp
  DEPS mimic_capture_dump mimic_core Eigen3::Eigen fmt::fmt)
