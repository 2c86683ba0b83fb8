# tracking: the skeleton fit (depth frames -> the followed user's 20 joints): scene (floor,
# background, segmentation, whom to follow), the body fit, the overlay and the fit's measures.
# Depends on capture and core only: the daemon links it on the board.
mimic_add_library(mimic_tracking
  SOURCES tracker.cpp depth_grid.cpp floor.cpp background.cpp segmentation.cpp user_choice.cpp
          user_points.cpp body_model.cpp extremities.cpp body_fit.cpp overlay.cpp
          track_metrics.cpp
  DEPS mimic_capture mimic_core Eigen3::Eigen fmt::fmt)
# Host side: truth.csv (the simulator's reader) as the measures want it, for `mimic track --truth`
# and the tests.
mimic_add_library(mimic_tracking_truth
  SOURCES truth_reader.cpp
  DEPS mimic_tracking mimic_simulate mimic_core)
