# The daemon's logic apart from any device: the button decoder, the kiosk's states and idle
# motion, text pictures, the latest-value hand-off, caches at start.
mimic_add_test(test_app
  SOURCES buttons_test.cpp kiosk_test.cpp text_image_test.cpp latest_slot_test.cpp run_stats_test.cpp
          caches_test.cpp
  DEPS mimic_app mimic_config_test_support mimic_deform mimic_geometry)
