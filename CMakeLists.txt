cmake_minimum_required(VERSION 3.25)
project(epobvh VERSION 0.1.0 DESCRIPTION "EPO-aware BVH builders and metrics" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(EPOBVH_BUILD_TESTS "Build the test suite" ON)
option(EPOBVH_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(EPOBVH_FUZZ "Build the libFuzzer targets of fuzz/ (clang; the fuzz preset)" OFF)
# The Python module is for /usr/bin/python3, the interpreter Debian's numpy and pytest belong to
# (another python3 may come first on PATH). It is off by default under the sanitizers (the debug
# and fuzz presets): an extension built with ASan imports only with libasan preloaded into the
# interpreter.
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter of the Python module")
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
set(python_default OFF)
if(pybind11_FOUND AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  set(python_default ON)
endif()
option(EPOBVH_PYTHON "Build the Python module epobvh (python/, docs/python.md)" ${python_default})
set(EPOBVH_SCENES_DIR "${PROJECT_SOURCE_DIR}/../shared/scenes" CACHE PATH
    "Real scenes for benchmarks and the tests that skip without them")

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(EpobvhDependencies)
include(EpobvhLibrary)

add_subdirectory(core)
add_subdirectory(builder)
add_subdirectory(metrics)
add_subdirectory(fit)
add_subdirectory(experiments)
add_subdirectory(cli)
if(EPOBVH_PYTHON)
  find_package(pybind11 CONFIG REQUIRED)
  add_subdirectory(python)
endif()

# The umbrella target a renderer links: everything but the CLI.
add_library(epobvh INTERFACE)
add_library(epobvh::epobvh ALIAS epobvh)
target_link_libraries(epobvh INTERFACE epobvh_core epobvh_builder epobvh_metrics epobvh_fit
                                       epobvh_experiments)

include(EpobvhInstall)

if(EPOBVH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EPOBVH_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(EPOBVH_FUZZ)
  add_subdirectory(fuzz)
endif()
