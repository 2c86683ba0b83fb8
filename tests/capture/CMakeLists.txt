mimic_add_test(test_capture SOURCES sensor_model_test.cpp fakenect_dump_test.cpp depth_statistics_test.cpp
  DEPS mimic_capture mimic_core)
