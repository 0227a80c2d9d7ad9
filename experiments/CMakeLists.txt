epobvh_add_library(experiments
  PUBLIC epobvh::builder epobvh::metrics epobvh::fit nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt)

# The report script: found in the source tree when run from a build, else where it is installed.
set(report_install_dir ${CMAKE_INSTALL_DATADIR}/epobvh)
target_compile_definitions(epobvh_experiments PRIVATE
  EPOBVH_REPORT_SCRIPT_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/report/report.py"
  EPOBVH_REPORT_SCRIPT_INSTALLED="${CMAKE_INSTALL_FULL_DATADIR}/epobvh/report.py")
install(FILES report/report.py DESTINATION ${report_install_dir})
