# The daemon's logic apart from any device: the button decoder.
mimic_add_test(test_app
  SOURCES buttons_test.cpp
  DEPS mimic_app)
