# The skeleton fit: the scene steps (floor, background, segmentation, whom to follow) on exact
# depth of simple rooms, the body fit, the overlay and the measures.
mimic_add_test(test_tracking
  SOURCES floor_test.cpp scene_test.cpp user_choice_test.cpp tracker_test.cpp measures_test.cpp
  DEPS mimic_tracking_truth mimic_tracking mimic_capture mimic_core)
# Its own binary: it replaces the global operator new to count allocations.
mimic_add_test(test_tracking_allocation
  SOURCES allocation_test.cpp
  DEPS mimic_tracking_truth mimic_tracking mimic_capture mimic_core)
