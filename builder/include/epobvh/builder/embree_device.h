#pragma once
// An Embree device and the translation of Embree's errors into exceptions, shared by the Embree
// builders and by metrics' Embree cross-check (which links the builder library for it), so that
// both report a failed call the same way. For epobvh's own libraries: it exposes Embree's C API.
//
// Embree reports errors through a callback from inside its C API; an exception thrown there
// would unwind through Embree's frames, so the callback only records the first error and
// `check()` throws it once control is back in our code.

#include <embree3/rtcore.h>

#include <mutex>
#include <string>

namespace epobvh::detail {

class EmbreeDevice {
 public:
  // threads > 0 configures the device with "threads=N" (Embree then caps TBB at N threads while
  // the device lives); 0 leaves Embree's default, all cores.
  explicit EmbreeDevice(int threads = 0);
  // Any configuration string rtcNewDevice takes. Throws std::runtime_error (as check() does,
  // naming rtcNewDevice and the string) when Embree makes no device of it.
  explicit EmbreeDevice(const std::string& config);
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;

  RTCDevice get() const { return device_; }

  // Throws std::runtime_error("<what>: Embree error <code name>: <Embree's message>") if Embree
  // has reported an error on this device (the first one), e.g. what = "rtcCommitScene".
  void check(const char* what) const;

 private:
  static void on_error(void* self, RTCError code, const char* message);

  RTCDevice device_ = nullptr;
  mutable std::mutex mutex_;
  RTCError code_ = RTC_ERROR_NONE;
  std::string message_;
};

// The enumerator's name, e.g. "RTC_ERROR_INVALID_ARGUMENT".
const char* embree_error_name(RTCError code);

}  // namespace epobvh::detail
