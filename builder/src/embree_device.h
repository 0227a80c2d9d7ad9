#pragma once
// An Embree device for one build, and the translation of Embree's errors into exceptions.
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
  explicit EmbreeDevice(int threads);
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;

  RTCDevice get() const { return device_; }

  // Throws std::runtime_error naming `what` and the first error Embree reported, if any.
  void check(const char* what) const;

 private:
  static void on_error(void* self, RTCError code, const char* message);

  RTCDevice device_ = nullptr;
  mutable std::mutex mutex_;
  RTCError code_ = RTC_ERROR_NONE;
  std::string message_;
};

}  // namespace epobvh::detail
