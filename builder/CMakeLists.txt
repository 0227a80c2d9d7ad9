# Embree is public: epobvh/builder/embree_device.h, which metrics uses too, exposes its C API.
epobvh_add_library(builder
  PUBLIC epobvh::core embree
  PRIVATE fmt::fmt)
