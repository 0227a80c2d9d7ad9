# A renderer's project: it knows nothing of epobvh's source tree, only the installed package.
cmake_minimum_required(VERSION 3.25)
project(epobvh_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(epobvh CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE epobvh::epobvh)
