# The motion pipeline: the joint filter against hand-computed sequences, retargeting on small
# cases, and end to end through the scene set-up (firmware/scene) on caches baked in the test,
# with both solver kinds.
mimic_add_test(test_motion
  SOURCES joint_filter_test.cpp retarget_test.cpp
  DEPS mimic_motion)

mimic_add_test(test_motion_end_to_end
  SOURCES motion_end_to_end_test.cpp
  DEPS mimic_scene mimic_scene_test_support mimic_deform_bake)

# From a simulated recording (the Kinect simulator's truth joints of a CMU clip) to the shipped
# armadillo: needs assimp-testmodels and the samples; skips without them.
mimic_add_test(test_motion_simulated
  SOURCES motion_simulated_test.cpp
  DEPS mimic_scene mimic_scene_test_support mimic_simulate
  LABELS slow)
