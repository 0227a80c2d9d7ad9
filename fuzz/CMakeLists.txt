# libFuzzer targets, one per reader (docs/reliability.md, "Fuzzing and sanitizers"). The fuzz
# preset builds the libraries with -fsanitize=fuzzer-no-link,address,undefined so that the fuzzer
# sees their coverage; only the targets link libFuzzer's main. scripts/fuzz.sh runs them.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "EPOBVH_FUZZ needs clang's libFuzzer: configure with the fuzz preset")
endif()

set(EPOBVH_FUZZ_TARGETS obj ply gltf gzip bvh rays config ray_spec camera builtin)
add_custom_target(epobvh_fuzz)

foreach(name ${EPOBVH_FUZZ_TARGETS})
  add_executable(fuzz_${name} ${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE epobvh::experiments ZLIB::ZLIB)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer -Wall -Wextra)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  add_dependencies(epobvh_fuzz fuzz_${name})
endforeach()

add_executable(fuzz_make_seeds make_seeds.cpp seed_scenes.cpp seed_formats.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE epobvh::experiments ZLIB::ZLIB)
target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(fuzz_make_seeds PRIVATE EPOBVH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(fuzz_make_seeds PRIVATE -Wall -Wextra)
set_target_properties(fuzz_make_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
add_dependencies(epobvh_fuzz fuzz_make_seeds)
