# Whether to build the Python module (python/, docs/python.md), decided before any library is
# defined: the module is a shared object, so the static libraries it links are built as
# position-independent code when it is on.
#
# YAWLAB_BUILD_PYTHON: AUTO (default) builds it when pybind11 and a Python 3 with its development
# files are found, except under YAWLAB_SANITIZE or YAWLAB_FUZZ (an uninstrumented interpreter cannot
# load an instrumented module); ON requires them; OFF never builds it.
#
# The interpreter: Python3_EXECUTABLE when given; else the first of `python3` on PATH and
# /usr/bin/python3 that imports numpy (the module returns numpy arrays, and the tests run there).
# A `python3` on PATH without numpy (e.g. a pyenv one) is passed over for Debian's, where
# `make deps` installs python3-numpy and python3-pytest.
set(YAWLAB_BUILD_PYTHON AUTO CACHE STRING "Build the Python module: AUTO, ON or OFF")
set_property(CACHE YAWLAB_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)

set(YAWLAB_PYTHON_ENABLED OFF)
if(YAWLAB_BUILD_PYTHON STREQUAL "AUTO" AND (YAWLAB_SANITIZE OR YAWLAB_FUZZ))
  message(STATUS "Python module: off under YAWLAB_SANITIZE / YAWLAB_FUZZ")
elseif(NOT YAWLAB_BUILD_PYTHON STREQUAL "OFF")
  if(NOT DEFINED Python3_EXECUTABLE)
    find_program(YAWLAB_PATH_PYTHON3 python3)
    foreach(candidate ${YAWLAB_PATH_PYTHON3} /usr/bin/python3)
      if(EXISTS "${candidate}")
        execute_process(COMMAND "${candidate}" -c "import numpy" RESULT_VARIABLE rc
                        OUTPUT_QUIET ERROR_QUIET)
        if(rc EQUAL 0)
          set(Python3_EXECUTABLE "${candidate}" CACHE FILEPATH "The Python of the yawlab module")
          break()
        endif()
      endif()
    endforeach()
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(YAWLAB_PYTHON_ENABLED ON)
    message(STATUS "Python module: on (${Python3_EXECUTABLE}, pybind11 ${pybind11_VERSION})")
  elseif(YAWLAB_BUILD_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "YAWLAB_BUILD_PYTHON=ON, but pybind11 or Python 3's development files were "
                        "not found (Debian: pybind11-dev python3-dev; `make deps` installs them)")
  else()
    message(STATUS "Python module: off (pybind11 or Python 3's development files not found)")
  endif()
endif()
