# tracking: the skeleton fit (depth frames -> the followed user's 20 joints): scene (floor,
# background, segmentation, whom to follow), the body fit, the overlay and the fit's measures.
# Depends on capture and core only: the daemon links it on the board.
include(GNUInstallDirs)
mimic_add_library(mimic_tracking
  SOURCES tracker.cpp depth_grid.cpp floor.cpp background.cpp segmentation.cpp user_choice.cpp
          user_points.cpp body_model.cpp extremities.cpp depth_features.cpp forest.cpp
          joint_votes.cpp body_fit.cpp overlay.cpp track_metrics.cpp
  DEPS mimic_capture mimic_core Eigen3::Eigen PkgConfig::XXHASH fmt::fmt)
# Where the forest detector looks for a model given none (forest.hpp, default_forest_path). No
# model is shipped yet: the one trained so far does not beat the extremities detector (README).
target_compile_definitions(mimic_tracking PRIVATE
  MIMIC_TRACKING_SOURCE_MODEL="${PROJECT_SOURCE_DIR}/configs/tracking/body_parts.forest"
  MIMIC_TRACKING_INSTALLED_MODEL="${CMAKE_INSTALL_FULL_DATADIR}/mimic/tracking/body_parts.forest")
# Host side: truth.csv (the simulator's reader) as the measures want it, for `mimic track --truth`
# and the tests.
mimic_add_library(mimic_tracking_truth
  SOURCES truth_reader.cpp
  DEPS mimic_tracking mimic_simulate mimic_core)
# Host side: training the forest from the simulator's split (`mimic train`).
mimic_add_library(mimic_tracking_training
  SOURCES training_set.cpp training_plan.cpp forest_training.cpp
  DEPS mimic_tracking mimic_simulate mimic_geometry mimic_core Threads::Threads fmt::fmt)
