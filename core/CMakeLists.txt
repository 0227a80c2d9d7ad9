epobvh_add_library(core
  PUBLIC TBB::tbb
  PRIVATE ZLIB::ZLIB assimp::assimp fmt::fmt)
