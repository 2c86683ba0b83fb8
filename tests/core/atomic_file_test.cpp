#include "firmware/core/atomic_file.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <string>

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

TEST(ReadRegularFile, ReadsAFileWithinItsLimit) {
  const fs::path dir = fs::temp_directory_path() / "mimic-read-regular";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "a.txt";
  mimic::write_file_atomic(file, std::string_view("0123456789"));
  EXPECT_EQ(mimic::read_regular_file(file, 10), "0123456789");
  EXPECT_EQ(mimic::read_regular_file(file, 1000), "0123456789");
  mimic::write_file_atomic(file, std::string_view(""));
  EXPECT_EQ(mimic::read_regular_file(file, 0), "");
  fs::remove_all(dir);
}

TEST(ReadRegularFile, RefusesWhatIsTooLargeOrNotARegularFile) {
  const fs::path dir = fs::temp_directory_path() / "mimic-read-regular-bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "big.txt";
  mimic::write_file_atomic(file, std::string(5000, 'x'));
  const auto message = [](const fs::path& path, std::uintmax_t limit) {
    try {
      mimic::read_regular_file(path, limit);
    } catch (const mimic::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(file, 4999),
            file.string() + ": 5000 bytes, more than the 4999 this input may have");
  EXPECT_NE(message(dir, 100).find("not a regular file"), std::string::npos);
  EXPECT_NE(message("/dev/zero", 100).find("not a regular file"), std::string::npos);
  // A FIFO with no writer: refused at once rather than blocking.
  const fs::path fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(message(fifo, 100).find("not a regular file"), std::string::npos);
  EXPECT_NE(message(dir / "missing", 100).find("no such file"), std::string::npos);
  fs::remove_all(dir);
}
