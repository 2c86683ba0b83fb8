# The daemon's system side: sd_notify against a test notify socket; and mimicd end to end under
# fakenect (a recording made by `mimic simulate`: a host build's), the libgpiod stand-in and the
# offscreen surface, with a test notify socket as systemd.
mimic_add_test(test_service_notify
  SOURCES service_notify_test.cpp
  DEPS mimic_system)

if(MIMIC_HOST_TOOLS)  # the recording comes from `mimic simulate`
  # Under ASan three of these fail for want of time (a first frame over 7 s, start-ups that say
  # nothing within their limits): left out of the ASan run ("slow") until that is understood.
  if(MIMIC_SANITIZE)
    set(mimicd_label slow)
  else()
    set(mimicd_label host)
  endif()
  mimic_add_test(test_mimicd
    SOURCES mimicd_test.cpp
    DEPS mimic_render mimic_core
    LABELS ${mimicd_label}
    TIMEOUT 300)
  add_dependencies(test_mimicd mimicd mimic mimic_gpiod_standin sample_caches)
  target_compile_definitions(test_mimicd PRIVATE
    MIMIC_FAKENECT_DIR="${FREENECT_LIBDIR}/fakenect"
    MIMIC_GPIOD_STANDIN_DIR="${MIMIC_GPIOD_STANDIN_DIR}")
endif()
