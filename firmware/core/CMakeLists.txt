mimic_add_library(mimic_core
  SOURCES log.cpp atomic_file.cpp file_policy.cpp huge_pages.cpp json.cpp
  DEPS fmt::fmt Threads::Threads)
