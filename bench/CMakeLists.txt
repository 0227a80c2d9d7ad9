# Benchmark programs: they print and record tables (docs/benchmarks.md); they are not tests.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE epobvh::experiments CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
                        embree)
  target_compile_options(${name} PRIVATE -Wall -Wextra -ffp-contract=off)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endforeach()
