#include "epobvh/builder/embree_device.h"

#include <fmt/format.h>

#include <stdexcept>

namespace epobvh::detail {

namespace {

[[noreturn]] void fail(const std::string& what, RTCError code, const std::string& message) {
  throw std::runtime_error(
      fmt::format("{}: Embree error {}: {}", what, embree_error_name(code), message));
}

}  // namespace

const char* embree_error_name(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE:
      return "RTC_ERROR_NONE";
    case RTC_ERROR_UNKNOWN:
      return "RTC_ERROR_UNKNOWN";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "RTC_ERROR_INVALID_ARGUMENT";
    case RTC_ERROR_INVALID_OPERATION:
      return "RTC_ERROR_INVALID_OPERATION";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "RTC_ERROR_OUT_OF_MEMORY";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "RTC_ERROR_UNSUPPORTED_CPU";
    case RTC_ERROR_CANCELLED:
      return "RTC_ERROR_CANCELLED";
  }
  return "unknown Embree error code";
}

EmbreeDevice::EmbreeDevice(int threads)
    : EmbreeDevice(threads > 0 ? fmt::format("threads={}", threads) : std::string()) {}

EmbreeDevice::EmbreeDevice(const std::string& config) {
  device_ = rtcNewDevice(config.c_str());
  // Without a device there is no callback: Embree keeps the code per thread, and no message.
  if (!device_)
    fail(fmt::format("rtcNewDevice(\"{}\")", config), rtcGetDeviceError(nullptr),
         "no device was made");
  rtcSetDeviceErrorFunction(device_, &EmbreeDevice::on_error, this);
}

EmbreeDevice::~EmbreeDevice() { rtcReleaseDevice(device_); }

void EmbreeDevice::on_error(void* self, RTCError code, const char* message) {
  auto* d = static_cast<EmbreeDevice*>(self);
  const std::lock_guard<std::mutex> lock(d->mutex_);
  if (d->code_ != RTC_ERROR_NONE) return;
  d->code_ = code;
  d->message_ = message ? message : "";
}

void EmbreeDevice::check(const char* what) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (code_ != RTC_ERROR_NONE) fail(what, code_, message_);
}

}  // namespace epobvh::detail
