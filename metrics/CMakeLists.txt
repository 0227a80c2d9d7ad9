# The builder library for its Embree device wrapper (epobvh/builder/embree_device.h) alone.
epobvh_add_library(metrics
  PUBLIC epobvh::core
  PRIVATE epobvh::builder embree fmt::fmt)
target_include_directories(epobvh_metrics PRIVATE ${STB_INCLUDE_DIR})
