epobvh_add_library(fit
  PUBLIC epobvh::metrics
  PRIVATE Ceres::ceres Eigen3::Eigen fmt::fmt)
