epobvh_add_library(metrics
  PUBLIC epobvh::core
  PRIVATE embree fmt::fmt)
target_include_directories(epobvh_metrics PRIVATE ${STB_INCLUDE_DIR})
