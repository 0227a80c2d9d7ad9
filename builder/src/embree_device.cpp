#include "embree_device.h"

#include <fmt/format.h>

#include <stdexcept>

namespace epobvh::detail {

namespace {

const char* error_name(RTCError code) {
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

}  // namespace

EmbreeDevice::EmbreeDevice(int threads) {
  const std::string config = threads > 0 ? fmt::format("threads={}", threads) : std::string();
  device_ = rtcNewDevice(config.c_str());
  if (!device_)
    throw std::runtime_error(fmt::format("rtcNewDevice(\"{}\") failed: {}", config,
                                         error_name(rtcGetDeviceError(nullptr))));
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
  if (code_ == RTC_ERROR_NONE) return;
  throw std::runtime_error(fmt::format("{} failed: {}: {}", what, error_name(code_), message_));
}

}  // namespace epobvh::detail
