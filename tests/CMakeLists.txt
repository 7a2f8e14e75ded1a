find_package(GTest REQUIRED)
# Ceres for its Jet type: the model is tested on the scalar the fitter runs it on.
find_package(Ceres REQUIRED)
include(GoogleTest)

# One test executable per *_test.cc, mirroring the source tree (tests/model/dynamics_test.cc tests
# model/dynamics.h). Every test links the whole stack; the libraries are small.
# The MPI launcher for the tests under mpirun (tests/cli/mpi_test.cc); "" without MPI: they skip.
set(YAWLAB_TEST_MPIEXEC "")
if(YAWLAB_HAVE_MPI AND MPIEXEC_EXECUTABLE)
  set(YAWLAB_TEST_MPIEXEC "${MPIEXEC_EXECUTABLE}")
endif()
file(GLOB_RECURSE YAWLAB_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc")
foreach(src ${YAWLAB_TEST_SOURCES})
  file(RELATIVE_PATH rel "${CMAKE_CURRENT_SOURCE_DIR}" "${src}")
  string(REPLACE "/" "_" name "${rel}")
  string(REPLACE ".cc" "" name "${name}")
  add_executable(${name} ${src})
  yawlab_warnings(${name})
  target_link_libraries(${name} PRIVATE ${YAWLAB_TEST_LIBS} Ceres::ceres GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE YAWLAB_DATA_DIR="${YAWLAB_DATA_DIR}"
                                             YAWLAB_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                                             YAWLAB_BINARY="$<TARGET_FILE:yawlab>"
                                             YAWLAB_MPIEXEC="${YAWLAB_TEST_MPIEXEC}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()

# The installed package (docs/install.md): install into a prefix inside the build tree, build
# examples/consumer against it with only CMAKE_PREFIX_PATH, check its peak |beta| against the
# installed `yawlab simulate`'s metrics.json.
add_test(NAME install_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_test.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 180)

# The Python module (docs/python.md): pytest on tests/python with the interpreter CMake chose and
# the package in build/python. It compares against this build's command.
if(YAWLAB_PYTHON_ENABLED)
  add_test(NAME python
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python PROPERTIES
    TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;YAWLAB_BINARY=$<TARGET_FILE:yawlab>;YAWLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# Every document the sources and docs cite exists in the repository (tests/docs/check_references.py),
# and the checker itself catches a broken link, a missing file and a missing section.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME doc_references
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_references.py
                   ${PROJECT_SOURCE_DIR})
  add_test(NAME doc_references_self_test
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_references.py
                   --self-test)
  # The shipped data files against docs/schemas/ (tests/docs/schemas_test.cc generates them), by
  # the script's own validator, and by python3-jsonschema as well where it is installed.
  add_test(NAME doc_schemas_validate
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/validate_schemas.py
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(doc_references doc_references_self_test doc_schemas_validate
                       PROPERTIES TIMEOUT 60)
endif()
