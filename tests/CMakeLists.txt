find_package(GTest REQUIRED)
include(GoogleTest)

# Helpers every test suite shares: where the real scenes and the docs are, small scenes, temp
# files.
add_library(epobvh_test_support INTERFACE)
target_include_directories(epobvh_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(epobvh_test_support INTERFACE
  EPOBVH_SCENES_DIR="${EPOBVH_SCENES_DIR}"
  EPOBVH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  EPOBVH_CLI="$<TARGET_FILE:epobvh_cli>")
target_link_libraries(epobvh_test_support INTERFACE GTest::gtest GTest::gtest_main)

# epobvh_add_test_suite(NAME LIBS...): one executable per folder of tests/, every *.cpp in it.
function(epobvh_add_test_suite name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${name} ${sources})
  target_link_libraries(test_${name} PRIVATE epobvh_test_support ${ARGN})
  target_compile_options(test_${name} PRIVATE -Wall -Wextra -ffp-contract=off)
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
endfunction()

# A program that runs use_huge_pages() and reports what it did (tests/core/test_huge_pages.cpp).
add_executable(huge_pages_probe probes/huge_pages_probe.cpp)
target_link_libraries(huge_pages_probe PRIVATE epobvh::core)

epobvh_add_test_suite(core epobvh::core epobvh::builder epobvh::metrics fmt::fmt ZLIB::ZLIB)
target_compile_definitions(test_core PRIVATE
  EPOBVH_HUGE_PAGES_PROBE="$<TARGET_FILE:huge_pages_probe>")
add_dependencies(test_core huge_pages_probe)
epobvh_add_test_suite(builder epobvh::builder epobvh::metrics fmt::fmt)
epobvh_add_test_suite(metrics epobvh::builder epobvh::metrics fmt::fmt embree)
epobvh_add_test_suite(fit epobvh::fit fmt::fmt)
epobvh_add_test_suite(experiments epobvh::experiments fmt::fmt nlohmann_json::nlohmann_json)
epobvh_add_test_suite(cli epobvh::core epobvh::builder epobvh::metrics epobvh::fit fmt::fmt nlohmann_json::nlohmann_json)
if(TARGET test_cli)
  add_dependencies(test_cli epobvh_cli)
endif()

# The exact-arithmetic checks of the clipping kernel need CGAL.
find_package(CGAL QUIET)
if(TARGET test_metrics AND CGAL_FOUND)
  target_link_libraries(test_metrics PRIVATE CGAL::CGAL)
endif()

# Every command block the docs mark runnable ("```sh test"), run against the built program.
add_test(NAME doc_blocks
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_doc_blocks.py ${PROJECT_SOURCE_DIR}
          ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(doc_blocks PROPERTIES LABELS docs TIMEOUT 900)

# A project outside this tree finds the installed package and links epobvh::epobvh. It is built
# with this build's flags: a consumer of sanitized libraries links the sanitizers' runtime too.
add_test(NAME consumer_package
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer -DGENERATOR=${CMAKE_GENERATOR}
          "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(consumer_package PROPERTIES LABELS package TIMEOUT 600)

# examples/renderer, built against the installed package, renders a small image; image_check
# (stb_image only) reads the PNGs for tests/renderer/run.cmake's checks.
add_executable(image_check renderer/image_check.cpp)
add_test(NAME renderer_package
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/renderer -DGENERATOR=${CMAKE_GENERATOR}
          "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
          -DEPOBVH=$<TARGET_FILE:epobvh_cli> -DCHECK=$<TARGET_FILE:image_check>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/renderer/run.cmake)
set_tests_properties(renderer_package PROPERTIES LABELS package TIMEOUT 600)

# The Python module's pytest suite, one test per file, with the interpreter the module was built
# for and the module of this build tree.
if(EPOBVH_PYTHON)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(file ${python_tests})
    get_filename_component(name ${file} NAME_WE)
    add_test(NAME python_${name}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python_${name} PROPERTIES LABELS python TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;EPOBVH_CLI=$<TARGET_FILE:epobvh_cli>;EPOBVH_SOURCE_DIR=${PROJECT_SOURCE_DIR};EPOBVH_BUILD_DIR=${PROJECT_BINARY_DIR}")
  endforeach()
endif()
