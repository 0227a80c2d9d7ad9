epobvh_add_library(experiments
  PUBLIC epobvh::builder epobvh::metrics epobvh::fit
  PRIVATE nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus fmt::fmt)
