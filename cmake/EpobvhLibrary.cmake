include(GNUInstallDirs)
# epobvh_add_library(NAME DEPENDS ...): the library of one top-level folder, built from its src/
# and exposing its include/ as the public header set, exported as epobvh::NAME.
function(epobvh_add_library name)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
  add_library(epobvh_${name} ${sources})
  add_library(epobvh::${name} ALIAS epobvh_${name})
  set_target_properties(epobvh_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(epobvh_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(epobvh_${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  target_compile_options(epobvh_${name} PRIVATE -Wall -Wextra -Wpedantic
    # Results must not depend on whether the compiler fused a multiply-add.
    -ffp-contract=off)
  install(TARGETS epobvh_${name} EXPORT epobvhTargets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
