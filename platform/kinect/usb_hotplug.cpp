#include "platform/kinect/usb_hotplug.hpp"

#include <sys/time.h>

#include <libusb.h>

#include "firmware/core/log.hpp"

namespace mimic::kinect {
namespace {
constexpr int kMicrosoftVendor = 0x045e;
constexpr int kKinectCamera = 0x02ae;
}  // namespace

struct UsbHotplug::Impl {
  Callback callback;
  libusb_context* ctx = nullptr;
  libusb_hotplug_callback_handle handle = 0;

  static int LIBUSB_CALL on_event(libusb_context*, libusb_device*, libusb_hotplug_event event,
                                  void* user) {
    auto* self = static_cast<Impl*>(user);
    self->callback(event == LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED);
    return 0;  // stay registered
  }
  ~Impl() {
    if (!ctx) return;
    if (handle) libusb_hotplug_deregister_callback(ctx, handle);
    libusb_exit(ctx);
  }
};

UsbHotplug::UsbHotplug(Callback callback) : impl_(std::make_unique<Impl>()) {
  impl_->callback = std::move(callback);
  if (libusb_init(&impl_->ctx) != 0) {
    impl_->ctx = nullptr;
    log::debug("kinect: libusb unavailable, no hot-plug notification");
    return;
  }
  if (!libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG)) {
    log::debug("kinect: libusb has no hot-plug support here");
    return;
  }
  const int rc = libusb_hotplug_register_callback(
      impl_->ctx,
      static_cast<libusb_hotplug_event>(LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED |
                                        LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT),
      LIBUSB_HOTPLUG_NO_FLAGS, kMicrosoftVendor, kKinectCamera, LIBUSB_HOTPLUG_MATCH_ANY,
      &Impl::on_event, impl_.get(), &impl_->handle);
  registered_ = rc == LIBUSB_SUCCESS;
  if (!registered_) log::debug("kinect: hot-plug registration failed: {}", libusb_error_name(rc));
}

UsbHotplug::~UsbHotplug() = default;

void UsbHotplug::poll() {
  if (!registered_) return;
  timeval zero{0, 0};
  libusb_handle_events_timeout_completed(impl_->ctx, &zero, nullptr);
}

}  // namespace mimic::kinect
