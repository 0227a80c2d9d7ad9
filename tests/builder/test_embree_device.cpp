// The Embree device wrapper: a failed Embree call surfaces as one std::runtime_error that names
// the call, the error code and Embree's message.

#include <embree3/rtcore.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "epobvh/builder/embree_device.h"

namespace epobvh::detail {
namespace {

// The message of the std::runtime_error f throws ("" and a failure when it throws none).
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::runtime_error";
  return "";
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

TEST(EmbreeDevice, AnUnusableConfigurationNamesRtcNewDevice) {
  const std::string msg = error_of([] { EmbreeDevice d(std::string("threads=abc")); });
  EXPECT_EQ(msg,
            "rtcNewDevice(\"threads=abc\"): Embree error RTC_ERROR_UNKNOWN: no device was made");
}

TEST(EmbreeDevice, AFailedCallSurfacesWithItsCodeNameAndMessage) {
  EmbreeDevice device(1);
  device.check("rtcNewDevice");  // nothing has failed yet
  RTCGeometry geom = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
  device.check("rtcNewGeometry");
  // Triangles have one vertex buffer slot unless they are motion blurred.
  rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 7, RTC_FORMAT_FLOAT3, 12, 3);
  const std::string msg = error_of([&] { device.check("rtcSetNewGeometryBuffer"); });
  const std::string prefix = "rtcSetNewGeometryBuffer: Embree error RTC_ERROR_INVALID_ARGUMENT: ";
  EXPECT_TRUE(starts_with(msg, prefix)) << msg;
  EXPECT_GT(msg.size(), prefix.size()) << "Embree's own message is missing: " << msg;

  // A later error of another kind does not hide the first one.
  RTCScene scene = rtcNewScene(device.get());
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_REFIT);
  EXPECT_TRUE(starts_with(error_of([&] { device.check("rtcSetSceneBuildQuality"); }),
                          "rtcSetSceneBuildQuality: Embree error RTC_ERROR_INVALID_ARGUMENT: "));
  rtcReleaseScene(scene);
  rtcReleaseGeometry(geom);
}

TEST(EmbreeDevice, ErrorNames) {
  EXPECT_STREQ(embree_error_name(RTC_ERROR_NONE), "RTC_ERROR_NONE");
  EXPECT_STREQ(embree_error_name(RTC_ERROR_UNKNOWN), "RTC_ERROR_UNKNOWN");
  EXPECT_STREQ(embree_error_name(RTC_ERROR_INVALID_ARGUMENT), "RTC_ERROR_INVALID_ARGUMENT");
  EXPECT_STREQ(embree_error_name(RTC_ERROR_INVALID_OPERATION), "RTC_ERROR_INVALID_OPERATION");
  EXPECT_STREQ(embree_error_name(RTC_ERROR_OUT_OF_MEMORY), "RTC_ERROR_OUT_OF_MEMORY");
  EXPECT_STREQ(embree_error_name(RTC_ERROR_UNSUPPORTED_CPU), "RTC_ERROR_UNSUPPORTED_CPU");
  EXPECT_STREQ(embree_error_name(RTC_ERROR_CANCELLED), "RTC_ERROR_CANCELLED");
}

}  // namespace
}  // namespace epobvh::detail
