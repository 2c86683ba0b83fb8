# The skeleton fit: the scene steps (floor, background, segmentation, whom to follow) on exact
# depth of simple rooms, the body fit, the overlay and the measures.
mimic_add_test(test_tracking
  SOURCES floor_test.cpp scene_test.cpp user_choice_test.cpp tracker_test.cpp measures_test.cpp
          scenario_test.cpp
  DEPS mimic_tracking_truth mimic_tracking mimic_capture mimic_core)
# Its own binary: it links the counting allocator (not under the sanitizers, which own it).
if(TARGET mimic_counting_allocator)
  mimic_add_test(test_tracking_allocation
    SOURCES allocation_test.cpp
    DEPS mimic_tracking mimic_capture mimic_core mimic_counting_allocator)
endif()
# `mimic track` run as an installer runs it, on a short recording it simulates first.
if(MIMIC_HOST_TOOLS)
  mimic_add_test(track_tool_test
    SOURCES track_tool_test.cpp
    DEPS mimic_capture mimic_core fmt::fmt
    LABELS host)
  target_compile_definitions(track_tool_test PRIVATE MIMIC_TOOL="$<TARGET_FILE:mimic>")
  add_dependencies(track_tool_test mimic samples)
endif()
# The fit's accuracy on the simulator split's held-out recordings, made in memory once per run;
# needs the build's sample bodies and Debian's motion capture.
mimic_add_test(test_tracking_accuracy
  SOURCES accuracy_test.cpp
  DEPS mimic_tracking mimic_simulate mimic_capture mimic_core fmt::fmt
  TIMEOUT 900
  LABELS slow)
add_dependencies(test_tracking_accuracy samples)
# Real Kinect v1 depth from ../shared/data (skipped, saying so, without it): plausibility.
mimic_add_test(test_tracking_real
  SOURCES real_recording_test.cpp
  DEPS mimic_tracking mimic_capture mimic_core)
# The body-part forest's file and its training, on one short recording of the split's training
# side (needs the build's sample bodies and Debian's motion capture).
mimic_add_test(test_tracking_forest
  SOURCES forest_test.cpp
  DEPS mimic_tracking_training mimic_tracking mimic_simulate mimic_core)
add_dependencies(test_tracking_forest samples)
# Where the fit's error comes from, on the split's training side (what it may be tuned on): per
# joint bias, depth against image-plane error, left/right swaps, hands in front of the torso.
mimic_add_test(test_tracking_decomposition
  SOURCES error_decomposition_test.cpp
  DEPS mimic_tracking mimic_simulate mimic_capture mimic_core fmt::fmt
  TIMEOUT 900
  LABELS slow)
add_dependencies(test_tracking_decomposition samples)
