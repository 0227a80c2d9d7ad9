# The Python module `epobvh`: the package python/epobvh/ with the compiled _epobvh beside it, in
# the build tree's python/ (PYTHONPATH=build/release/python) and installed under the prefix
# (docs/python.md).
pybind11_add_module(epobvh_python MODULE src/module.cpp src/scene.cpp src/tree.cpp src/metrics.cpp
                    src/fit.cpp src/experiments.cpp)
set_target_properties(epobvh_python PROPERTIES OUTPUT_NAME _epobvh
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/epobvh)
target_link_libraries(epobvh_python PRIVATE epobvh::epobvh fmt::fmt)
target_compile_options(epobvh_python PRIVATE -Wall -Wextra -ffp-contract=off)

set(package_files __init__.py __init__.pyi experiment.pyi py.typed)
foreach(f ${package_files})
  configure_file(epobvh/${f} ${PROJECT_BINARY_DIR}/python/epobvh/${f} COPYONLY)
  list(APPEND installed ${PROJECT_BINARY_DIR}/python/epobvh/${f})
endforeach()

# The posix_prefix scheme's lib/pythonX.Y/site-packages: what a virtual environment at the prefix,
# or PYTHONPATH, finds. Debian's own /usr prefix wants lib/python3/dist-packages.
set(EPOBVH_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE PATH "Where `cmake --install` puts the epobvh package, under the prefix")
install(TARGETS epobvh_python LIBRARY DESTINATION ${EPOBVH_PYTHON_INSTALL_DIR}/epobvh COMPONENT python)
install(FILES ${installed} DESTINATION ${EPOBVH_PYTHON_INSTALL_DIR}/epobvh COMPONENT python)
