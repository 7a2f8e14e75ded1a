# The Python module (docs/python.md), built into build/python/yawlab/: the package's
# __init__.py (copied from python/yawlab/) and _core, the C++ extension. Use it with
#   PYTHONPATH=build/python python3 -c 'import yawlab'
# `make python` builds it alone; `make test` builds it with everything and runs tests/python.
set(YAWLAB_PYTHON_PACKAGE_DIR "${PROJECT_BINARY_DIR}/python/yawlab")

pybind11_add_module(yawlab_python MODULE yawlab_module.cc)
target_link_libraries(yawlab_python PRIVATE yawlab_commands)
# The static libraries' symbols stay inside the module: calls between them bind directly (no PLT),
# and they cannot clash with another extension's.
target_link_options(yawlab_python PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(yawlab_python PROPERTIES OUTPUT_NAME _core
                                               LIBRARY_OUTPUT_DIRECTORY "${YAWLAB_PYTHON_PACKAGE_DIR}")
yawlab_warnings(yawlab_python)

# The pure-Python part, copied at build time (an edit is picked up by the next build).
set(python_sources "${CMAKE_CURRENT_SOURCE_DIR}/yawlab/__init__.py")
set(python_copies)
foreach(src ${python_sources})
  get_filename_component(name "${src}" NAME)
  add_custom_command(OUTPUT "${YAWLAB_PYTHON_PACKAGE_DIR}/${name}"
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different "${src}"
                             "${YAWLAB_PYTHON_PACKAGE_DIR}/${name}"
                     DEPENDS "${src}" COMMENT "yawlab Python package: ${name}")
  list(APPEND python_copies "${YAWLAB_PYTHON_PACKAGE_DIR}/${name}")
endforeach()
add_custom_target(yawlab_python_sources ALL DEPENDS ${python_copies})
add_dependencies(yawlab_python yawlab_python_sources)
