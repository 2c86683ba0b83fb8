# capture: what a depth frame is, the Kinect v1 sensor model, the depth-source seam, and fakenect
# dumps read/written without libfreenect (the libfreenect adapter lives in platform/kinect).
mimic_add_library(mimic_capture
  SOURCES sensor_model.cpp fakenect_dump.cpp dump_source.cpp record.cpp depth_statistics.cpp
  DEPS mimic_core Eigen3::Eigen fmt::fmt)
