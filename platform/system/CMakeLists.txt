# platform/system: systemd's service notifications (sd_notify), libsystemd's one user.
mimic_add_library(mimic_system
  SOURCES service_notify.cpp
  DEPS mimic_core PkgConfig::SYSTEMD fmt::fmt)
