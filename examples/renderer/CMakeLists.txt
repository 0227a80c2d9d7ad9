# An ambient-occlusion renderer built on the installed epobvh package only:
#   cmake -S examples/renderer -B build/renderer -DCMAKE_PREFIX_PATH=/path/to/prefix
cmake_minimum_required(VERSION 3.25)
project(epobvh_renderer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(epobvh CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)  # Debian: libstb-dev

add_executable(renderer main.cpp render.cpp)
target_include_directories(renderer SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(renderer PRIVATE epobvh::epobvh Threads::Threads)
target_compile_options(renderer PRIVATE -Wall -Wextra)
