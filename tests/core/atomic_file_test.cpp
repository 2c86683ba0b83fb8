#include "firmware/core/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "firmware/core/error.hpp"

namespace fs = std::filesystem;

TEST(AtomicFile, WritesAndReplacesWithoutLeavingTemporaries) {
  const fs::path dir = fs::temp_directory_path() / "mimic-atomic-test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "a.txt";
  mimic::write_file_atomic(file, std::string_view("first"));
  mimic::write_file_atomic(file, std::string_view("second"));
  EXPECT_EQ(mimic::read_file(file), "second");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(AtomicFile, FailingWriterLeavesNothingBehind) {
  const fs::path dir = fs::temp_directory_path() / "mimic-atomic-fail";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "b.bin";
  EXPECT_THROW(mimic::write_file_atomic(file, [](int) { throw mimic::Error("writer failed"); }),
               mimic::Error);
  EXPECT_FALSE(fs::exists(file));
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(AtomicFile, MissingDirectoryIsNamedInTheError) {
  try {
    mimic::write_file_atomic("/nonexistent-dir/x.bin", std::string_view("x"));
    FAIL() << "expected an error";
  } catch (const mimic::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.bin"), std::string::npos);
  }
}
