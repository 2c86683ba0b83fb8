# The daemon's system side: sd_notify against a test notify socket; and mimicd end to end under
# fakenect (a recording made by `mimic simulate`: a host build's), the libgpiod stand-in and the
# offscreen surface, with a test notify socket as systemd.
mimic_add_test(test_service_notify
  SOURCES service_notify_test.cpp
  DEPS mimic_system)

if(MIMIC_HOST_TOOLS)  # the recording comes from `mimic simulate`
  # Under ASan: two of the three failures were the test's own child hanging in malloc between
  # fork and exec (fixed), the third a first frame over 7 s judged a stalled thread (READY now
  # waits for it). FollowsSwitchesReloadsAndStops still misses its timing there on a loaded
  # machine (the visitor first followed at 15 s, a stop in 1.7 s; no sanitizer report), so the
  # ASan run still leaves these out ("slow").
  # Under ThreadSanitizer it is the daemon's threaded test (label "threaded": the tsan preset's
  # tests); a report makes mimicd exit 66, which the test's exit-status checks catch.
  if(MIMIC_SANITIZE)
    set(mimicd_label slow)
  elseif(MIMIC_SANITIZE_THREAD)
    set(mimicd_label threaded)
  else()
    set(mimicd_label host)
  endif()
  mimic_add_test(test_mimicd
    SOURCES mimicd_test.cpp
    DEPS mimic_render mimic_capture mimic_core
    LABELS ${mimicd_label}
    TIMEOUT 300)
  add_dependencies(test_mimicd mimicd mimic mimic_gpiod_standin sample_caches)
  target_compile_definitions(test_mimicd PRIVATE
    MIMIC_FAKENECT_DIR="${FREENECT_LIBDIR}/fakenect"
    MIMIC_GPIOD_STANDIN_DIR="${MIMIC_GPIOD_STANDIN_DIR}")

  # The long run (issue 13): 100,000 frames through mimicd (9.4 min at load 8-10 on the 2-core
  # VM, 6.8 min of CPU: fakenect paces it at 2 ms a frame, the shared CPU slows it). Label "slow":
  # the Release phase runs it; the sanitizer phases (and the cross builds) leave it out.
  if(NOT MIMIC_SANITIZE AND NOT MIMIC_SANITIZE_THREAD)
    mimic_add_test(test_soak
      SOURCES soak_test.cpp
      DEPS mimic_capture mimic_core
      LABELS slow
      TIMEOUT 900
      COST 400)
    add_dependencies(test_soak mimicd mimic mimic_gpiod_standin sample_caches)
    target_compile_definitions(test_soak PRIVATE
      MIMIC_FAKENECT_DIR="${FREENECT_LIBDIR}/fakenect"
      MIMIC_GPIOD_STANDIN_DIR="${MIMIC_GPIOD_STANDIN_DIR}")
  endif()
endif()
