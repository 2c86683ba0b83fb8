# The daemon's system side: sd_notify against a test notify socket.
mimic_add_test(test_service_notify
  SOURCES service_notify_test.cpp
  DEPS mimic_system)
