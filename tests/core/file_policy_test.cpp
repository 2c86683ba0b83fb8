// The input limits and the output policy (core/file_policy.hpp), and write_file_atomic applying
// it: every refusal names the path, says what it is instead, and carries its exit status.
#include "firmware/core/file_policy.hpp"

#include <sys/stat.h>

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"

namespace {

namespace fs = std::filesystem;
using mimic::ErrorKind;

struct Refusal {
  std::string message;
  ErrorKind kind = ErrorKind::data;
  bool refused = false;
};

template <typename F>
Refusal refusal(F&& f) {
  try {
    f();
  } catch (const mimic::Error& e) {
    return {e.what(), e.kind(), true};
  }
  return {};
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("mimic-file-policy-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(FilePolicy, InputsMustBeRegularFilesWithinTheirLimit) {
  const fs::path dir = fresh_dir("inputs");
  const fs::path file = dir / "a.txt";
  mimic::write_file_atomic(file, std::string(100, 'x'));
  EXPECT_EQ(mimic::check_input_file(file, 100), 100u);
  auto r = refusal([&] { mimic::check_input_file(file, 99); });
  EXPECT_EQ(r.message, file.string() + ": 100 bytes, more than the 99 this input may have");
  EXPECT_EQ(r.kind, ErrorKind::data);
  r = refusal([&] { mimic::check_input_file(dir / "missing", 99); });
  EXPECT_EQ(r.message, (dir / "missing").string() + ": no such file");
  EXPECT_EQ(r.kind, ErrorKind::no_input);
  r = refusal([&] { mimic::check_input_file(dir, 99); });
  EXPECT_EQ(r.message, dir.string() + ": is a directory, not a regular file");
  EXPECT_EQ(r.kind, ErrorKind::no_input);
  r = refusal([&] { mimic::check_input_file("/dev/zero", 99); });
  EXPECT_EQ(r.message, "/dev/zero: is a character device, not a regular file");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  r = refusal([&] { mimic::check_input_file(dir / "fifo", 99); });
  EXPECT_EQ(r.message, (dir / "fifo").string() + ": is a FIFO, not a regular file");
  // The head reader: the same checks, a bounded read.
  EXPECT_EQ(mimic::read_regular_file_head(file, 1000, 10), std::string(10, 'x'));
  EXPECT_EQ(mimic::read_regular_file_head(file, 1000, 1000).size(), 100u);
  EXPECT_TRUE(refusal([&] { mimic::read_regular_file_head(file, 50, 10); }).refused);
  EXPECT_TRUE(refusal([&] { mimic::read_regular_file_head(dir / "fifo", 50, 10); }).refused);
  fs::remove_all(dir);
}

TEST(FilePolicy, OutputsGoToRegularFilesOrNewPathsNeverOverAnInput) {
  const fs::path dir = fresh_dir("outputs");
  const fs::path input = dir / "in.off";
  mimic::write_file_atomic(input, std::string("input"));
  fs::create_hard_link(input, dir / "link.off");
  fs::create_symlink(input, dir / "symlink.off");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  const std::vector<fs::path> inputs = {input};
  mimic::check_output_file(dir / "new.off", inputs);  // a new path
  mimic::write_file_atomic(dir / "old.off", std::string("x"));
  mimic::check_output_file(dir / "old.off", inputs);  // a regular file, no input
  for (const fs::path& same :
       {input, dir / "link.off", dir / "symlink.off", dir / "." / "in.off"}) {
    const auto r = refusal([&] { mimic::check_output_file(same, inputs); });
    EXPECT_EQ(r.kind, ErrorKind::cannot_create) << same;
    EXPECT_NE(r.message.find(same.string() + ": is the input " + input.string()), std::string::npos)
        << r.message;
  }
  for (const auto& [path, what] : std::vector<std::pair<fs::path, std::string>>{
           {"/dev/null", "is a character device"},
           {dir / "fifo", "is a FIFO"},
           {dir, "is a directory"},
           {dir / "no" / "x.off", "does not exist"},
           {input / "x.off", "is a regular file, not a folder"}}) {
    const auto r = refusal([&] { mimic::check_output_file(path, inputs); });
    EXPECT_EQ(r.kind, ErrorKind::cannot_create) << path;
    EXPECT_NE(r.message.find(path.string() + ": "), std::string::npos) << r.message;
    EXPECT_NE(r.message.find(what), std::string::npos) << r.message;
  }
  // Folders: a new path or a folder that holds no input.
  mimic::check_output_dir(dir / "frames", inputs);
  mimic::check_output_dir(dir, inputs);  // holds an input: frames written beside a truth.csv
  EXPECT_EQ(refusal([&] { mimic::check_output_dir("/dev/null", inputs); }).kind,
            ErrorKind::cannot_create);
  EXPECT_NE(refusal([&] { mimic::check_output_dir(input, inputs); }).message.find("is a regular"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(FilePolicy, WriteFileAtomicNeverReplacesASpecialFile) {
  const fs::path dir = fresh_dir("atomic");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  const auto r = refusal([&] { mimic::write_file_atomic(dir / "fifo", std::string("x")); });
  EXPECT_EQ(r.kind, ErrorKind::cannot_create);
  EXPECT_NE(r.message.find("is a FIFO"), std::string::npos) << r.message;
  EXPECT_TRUE(fs::is_fifo(dir / "fifo"));
  EXPECT_TRUE(refusal([&] { mimic::write_file_atomic("/dev/null", std::string("x")); }).refused);
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  // Nothing left behind: only the FIFO is in the folder.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(FilePolicy, FreeSpaceIsCheckedBeforeALongWrite) {
  const fs::path dir = fresh_dir("space");
  mimic::check_free_space(dir / "new" / "folder", 1 << 20);  // a megabyte fits anywhere here
  const auto r = refusal([&] { mimic::check_free_space(dir / "x", std::uintmax_t{1} << 60); });
  EXPECT_EQ(r.kind, ErrorKind::io);
  EXPECT_NE(r.message.find((dir / "x").string() + ": needs about"), std::string::npos) << r.message;
  fs::remove_all(dir);
}

}  // namespace
