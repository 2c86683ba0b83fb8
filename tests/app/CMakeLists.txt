# The daemon's logic apart from any device: the button decoder, the kiosk's states and idle
# motion, text pictures, the latest-value hand-off, caches at start.
mimic_add_test(test_app
  SOURCES buttons_test.cpp kiosk_test.cpp text_image_test.cpp latest_slot_test.cpp run_stats_test.cpp
  DEPS mimic_app mimic_config_test_support mimic_deform_runtime mimic_geometry
  LABELS threaded)  # the latest-value hand-off across threads: the tsan preset runs these
# Caches at start, with the bake run as mimicd runs it (mimic-bake, a program of this build: not
# started under the cross presets' emulator, hence "host").
mimic_add_test(test_app_caches
  SOURCES caches_test.cpp
  DEPS mimic_app mimic_config_test_support mimic_deform_bake mimic_deform_runtime mimic_geometry
  LABELS host)
add_dependencies(test_app_caches mimic-bake)
target_compile_definitions(test_app_caches PRIVATE MIMIC_BAKE_PROGRAM="$<TARGET_FILE:mimic-bake>")
