# Embree is public: epobvh/builder/embree_device.h, which metrics uses too, exposes its C API.
# Boost (headers only): the binned search keeps its bins in small_vectors.
epobvh_add_library(builder
  PUBLIC epobvh::core embree Boost::headers
  PRIVATE fmt::fmt)
