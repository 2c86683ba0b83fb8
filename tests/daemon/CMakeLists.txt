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
  # Under ThreadSanitizer one end-to-end test is registered: the follow/switch/reload/stop one,
  # which drives every thread of mimicd (Kinect events, frame, render, control, the reload's
  # worker); the fault tests stay Release and ASan's. The recording and the sample caches come
  # from the Release build (tests/run builds it first, as the cross presets' caches do): a
  # TSan-built `mimic` would take minutes to bake and simulate, and is not what the test is
  # about. A report makes mimicd (or the test) exit 66, which the test's exit-status checks (or
  # ctest) catch; Mesa's own reports are suppressed (tsan.supp). Not yet in the tsan preset
  # (label "slow", and its build preset leaves test_mimicd out): at load 12 on the 2-core VM it
  # misses the test's timings (129 s; the first frame with the visitor 22 s after the first
  # frame, against the 2.1 s button press; attract not within 60 s; SIGTERM in 1.8 s), with no
  # TSan report. (Before capture's b5c72b3 the replay's check alone took over a minute there.)
  if(MIMIC_SANITIZE OR MIMIC_SANITIZE_THREAD)
    set(mimicd_label slow)
  else()
    set(mimicd_label host)
  endif()
  mimic_add_test(test_mimicd
    SOURCES mimicd_test.cpp
    DEPS mimic_render mimic_capture mimic_core
    LABELS ${mimicd_label}
    TIMEOUT 300)
  target_compile_definitions(test_mimicd PRIVATE
    MIMIC_FAKENECT_DIR="${FREENECT_LIBDIR}/fakenect"
    MIMIC_GPIOD_STANDIN_DIR="${MIMIC_GPIOD_STANDIN_DIR}")
  if(MIMIC_SANITIZE_THREAD)
    set(MIMIC_RELEASE_BUILD ${PROJECT_SOURCE_DIR}/build/release CACHE PATH
        "The Release build whose mimic tool and sample caches the TSan daemon test uses")
    add_dependencies(test_mimicd mimicd mimic_gpiod_standin)
    target_compile_definitions(test_mimicd PRIVATE
      MIMIC_DAEMON_SAMPLES_DIR="${MIMIC_RELEASE_BUILD}/samples"
      MIMIC_DAEMON_TOOL="${MIMIC_RELEASE_BUILD}/firmware/tools/mimic")
    add_test(NAME MimicdUnderTsan.FollowsSwitchesReloadsAndStops
             COMMAND test_mimicd --gtest_filter=MimicdTest.FollowsSwitchesReloadsAndStops)
    set_tests_properties(MimicdUnderTsan.FollowsSwitchesReloadsAndStops PROPERTIES
      LABELS slow TIMEOUT 300 SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
      ENVIRONMENT "TSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/tsan.supp")
  else()
    add_dependencies(test_mimicd mimicd mimic mimic_gpiod_standin sample_caches)
  endif()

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
