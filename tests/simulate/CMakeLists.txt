# The Kinect v1 simulator: BVH reading and joint mapping, the rigged body and its truth joints, the
# sensor model as the simulator applies it, poses and clips as motion, scenes of several people,
# the kiosk scenarios, the train/report split, truth.csv, and its realism against a real Kinect
# recording (../shared/data/kinect/openiss-standing; skipped when absent).
mimic_add_test(test_simulate
  SOURCES bvh_test.cpp sensor_test.cpp simulator_test.cpp truth_csv_test.cpp pose_test.cpp
    scene_test.cpp scenario_test.cpp split_test.cpp
  DEPS mimic_simulate mimic_capture mimic_geometry mimic_core
  LABELS host)  # the simulator is host side: the cross presets leave it out
# The realism comparison reads the whole real recording and simulates 20 cluttered frames.
mimic_add_test(test_simulate_realism
  SOURCES realism_test.cpp
  DEPS mimic_simulate mimic_capture mimic_geometry mimic_core
  LABELS slow)
