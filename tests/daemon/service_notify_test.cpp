// sd_notify through platform/system against a test notify socket: what READY, STATUS, WATCHDOG,
// RELOADING, STOPPING and EXTEND_TIMEOUT send, the watchdog interval read from the environment,
// and nothing sent without NOTIFY_SOCKET.
#include "platform/system/service_notify.hpp"

#include <unistd.h>

#include <gtest/gtest.h>

#include "tests/daemon/notify_socket.hpp"

namespace mimic::system {
namespace {
using namespace std::chrono_literals;

std::filesystem::path socket_path(const char* name) {
  return std::filesystem::path(MIMIC_BINARY_DIR) / "tests" / "daemon" / name;
}

TEST(ServiceNotify, SendsTheProtocolsMessages) {
  test::NotifySocket socket(socket_path("notify-messages"));
  ::setenv("NOTIFY_SOCKET", socket.path().c_str(), 1);
  ::setenv("WATCHDOG_USEC", "4000000", 1);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  const ServiceNotify notify;
  ASSERT_TRUE(notify.enabled());
  ASSERT_TRUE(notify.watchdog_interval());
  EXPECT_EQ(*notify.watchdog_interval(), 4s);
  notify.ready("armadillo / mirror\nnobody in front");
  EXPECT_EQ(socket.receive(1s), "READY=1\nSTATUS=armadillo / mirror nobody in front");
  notify.status("man / puppet, a visitor, 30.0 fps");
  EXPECT_EQ(socket.receive(1s), "STATUS=man / puppet, a visitor, 30.0 fps");
  notify.watchdog();
  EXPECT_EQ(socket.receive(1s), "WATCHDOG=1");
  notify.watchdog_trigger("render thread stuck for 9 s");
  EXPECT_EQ(socket.receive(1s), "WATCHDOG=trigger\nSTATUS=render thread stuck for 9 s");
  notify.reloading();
  EXPECT_EQ(socket.receive(1s), "RELOADING=1");
  notify.stopping();
  EXPECT_EQ(socket.receive(1s), "STOPPING=1");
  notify.extend_timeout(30s);
  EXPECT_EQ(socket.receive(1s), "EXTEND_TIMEOUT_USEC=30000000");
  EXPECT_FALSE(socket.receive(100ms));
}

TEST(ServiceNotify, AnotherProcessesWatchdogIsNotOurs) {
  ::setenv("WATCHDOG_USEC", "4000000", 1);
  ::setenv("WATCHDOG_PID", "1", 1);
  EXPECT_FALSE(ServiceNotify().watchdog_interval());
}

TEST(ServiceNotify, WithoutNotifySocketNothingIsSent) {
  test::NotifySocket socket(socket_path("notify-none"));
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  const ServiceNotify notify;
  EXPECT_FALSE(notify.enabled());
  EXPECT_FALSE(notify.watchdog_interval());
  notify.ready("x");
  notify.watchdog();
  EXPECT_FALSE(socket.receive(100ms));
}

}  // namespace
}  // namespace mimic::system
