// write_file_atomic when close() fails (EIO on a network file system, a full disk with delayed
// allocation): Linux has released the descriptor all the same, so it must not be closed again
// (by then another thread may own that number), the temporary file goes and the error says so.
// A failing close cannot be provoked on a local file system: this test binary wraps close()
// itself, failing it once for the descriptor the writer is handed, and counts the closes.
#include <sys/syscall.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <filesystem>
#include <string>

#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"

namespace {

std::atomic<int> g_fail_fd{-1};
std::array<std::atomic<int>, 1024> g_closes{};

}  // namespace

extern "C" int close(int fd) {
  if (fd >= 0 && fd < static_cast<int>(g_closes.size())) ++g_closes[static_cast<std::size_t>(fd)];
  const long result = syscall(SYS_close, fd);
  int expected = fd;
  if (fd >= 0 && g_fail_fd.compare_exchange_strong(expected, -1)) {
    errno = EIO;  // released, as Linux does, and reported as failed
    return -1;
  }
  return static_cast<int>(result);
}

namespace fs = std::filesystem;

TEST(AtomicFileClose, AFailedCloseIsReportedAndNotRepeated) {
  const fs::path dir =
      fs::temp_directory_path() / ("mimic-atomic-close-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "c.bin";
  int handed = -1;
  try {
    mimic::write_file_atomic(file, [&](int fd) {
      handed = fd;
      g_closes[static_cast<std::size_t>(fd)] = 0;
      g_fail_fd = fd;
      ASSERT_EQ(::write(fd, "abc", 3), 3);
    });
    FAIL() << "no error";
  } catch (const mimic::Error& e) {
    EXPECT_NE(std::string(e.what()).find("close failed"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  ASSERT_GE(handed, 0);
  EXPECT_EQ(g_closes[static_cast<std::size_t>(handed)].load(), 1) << "closed more than once";
  EXPECT_FALSE(fs::exists(file));
  EXPECT_TRUE(fs::is_empty(dir)) << "the temporary file is left behind";
  fs::remove_all(dir);
}

TEST(AtomicFileClose, AWriterErrorClosesOnce) {
  const fs::path dir =
      fs::temp_directory_path() / ("mimic-atomic-close-w-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  int handed = -1;
  EXPECT_THROW(mimic::write_file_atomic(dir / "d.bin",
                                        [&](int fd) {
                                          handed = fd;
                                          g_closes[static_cast<std::size_t>(fd)] = 0;
                                          throw mimic::Error("writer failed");
                                        }),
               mimic::Error);
  ASSERT_GE(handed, 0);
  EXPECT_EQ(g_closes[static_cast<std::size_t>(handed)].load(), 1);
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}
