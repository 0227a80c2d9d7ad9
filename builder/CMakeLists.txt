epobvh_add_library(builder
  PUBLIC epobvh::core
  PRIVATE embree fmt::fmt)
