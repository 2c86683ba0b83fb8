# mimic_motion: joint filter (Eq. 4), form scaling and retargeting (Eq. 5-7), the frame pipeline.
mimic_add_library(mimic_motion
  SOURCES joint_filter.cpp retarget.cpp motion.cpp
  DEPS mimic_config mimic_core Eigen3::Eigen fmt::fmt)
