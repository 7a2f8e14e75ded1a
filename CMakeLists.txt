cmake_minimum_required(VERSION 3.20)
project(yawlab VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(YAWLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(YAWLAB_BUILD_TESTS "Build the GoogleTest suite" ON)
option(YAWLAB_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(YAWLAB_FUZZ "Build the libFuzzer targets under fuzz/ (needs clang)" OFF)
include(cmake/YawlabPython.cmake)  # YAWLAB_BUILD_PYTHON: AUTO, ON, OFF
option(YAWLAB_MPI "Spread montecarlo, tune and suite runs over MPI ranks when MPI is found" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt 9 REQUIRED)
set(YAWLAB_HAVE_MPI OFF)
if(YAWLAB_MPI)
  find_package(MPI COMPONENTS CXX)  # tuning/parallel_map.cc; without it, threads only
  if(MPI_CXX_FOUND)
    set(YAWLAB_HAVE_MPI ON)
  endif()
endif()

if(YAWLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Position-independent code: the static libraries go into shared modules (cli/ yawlab_verbs, the
# Python module). With -fPIC alone GCC must assume that any global function may be interposed at
# load time, so it inlines none of them into their callers (the closed loop runs slower); the
# libraries are static and nothing interposes their functions.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-fno-semantic-interposition)
  # Each function and object in its own section, so that a link with --gc-sections (the static
  # command, cli/CMakeLists.txt) drops what it does not reach.
  add_compile_options(-ffunction-sections -fdata-sections)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Warnings are errors on our own targets only (not on third-party headers, which are SYSTEM).
function(yawlab_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror -Wshadow
                                           -Wnon-virtual-dtor -Wno-unused-parameter)
endfunction()

# A library's headers: the source tree when building, <prefix>/include when installed (each header
# keeps its model/, control/, tuning/, validation/ path). Its exported name drops the prefix:
# yawlab_control_io is yawlab::control_io in the installed package.
# fmt: its headers (Debian's libfmt-dev) and its implementation compiled once, yawlab_fmt
# (model/io/fmt_implementation.cc), private to each library that formats.
function(yawlab_uses_fmt target)
  target_link_libraries(${target} PRIVATE yawlab_fmt)
endfunction()

function(yawlab_library_includes target)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  string(REGEX REPLACE "^yawlab_" "" export_name ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
endfunction()

# Where the shipped data lives, so every command runs with no arguments beyond the verb.
set(YAWLAB_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")
# ... and where it is installed (relative to the prefix).
set(YAWLAB_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/yawlab/data")
add_compile_definitions(YAWLAB_VERSION="${PROJECT_VERSION}")

add_subdirectory(model)
add_subdirectory(control)
add_subdirectory(sim)
add_subdirectory(tuning)
add_subdirectory(validation)
add_subdirectory(cli)
if(YAWLAB_PYTHON_ENABLED)
  add_subdirectory(python)
endif()

if(YAWLAB_SANITIZE)
  # The libraries are instrumented: whatever links them (an installed package's consumer too)
  # needs the sanitizer runtimes.
  target_link_options(yawlab_model INTERFACE -fsanitize=address,undefined)
endif()

# Install: `cmake --install build --prefix P` (docs/install.md).
set(YAWLAB_LIBRARIES yawlab_fmt yawlab_model yawlab_model_io yawlab_control yawlab_control_io yawlab_sim yawlab_sim_io
                     yawlab_parallel
                     yawlab_uncertainty yawlab_tuning yawlab_validation yawlab_design)
set(YAWLAB_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/yawlab")
install(TARGETS ${YAWLAB_LIBRARIES} yawlab EXPORT yawlabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY model control sim tuning validation DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
install(DIRECTORY data/ DESTINATION ${YAWLAB_INSTALL_DATADIR})
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(EXPORT yawlabTargets NAMESPACE yawlab:: DESTINATION ${YAWLAB_CMAKE_DIR})
configure_package_config_file(cmake/yawlabConfig.cmake.in
                              "${PROJECT_BINARY_DIR}/yawlabConfig.cmake"
                              INSTALL_DESTINATION ${YAWLAB_CMAKE_DIR}
                              PATH_VARS YAWLAB_INSTALL_DATADIR)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/yawlabConfigVersion.cmake"
                                 COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/yawlabConfig.cmake" "${PROJECT_BINARY_DIR}/yawlabConfigVersion.cmake"
        DESTINATION ${YAWLAB_CMAKE_DIR})

set(YAWLAB_TEST_LIBS yawlab_design yawlab_validation yawlab_tuning yawlab_sim_io yawlab_sim yawlab_control_io
                     yawlab_control yawlab_model_io yawlab_model)

if(YAWLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(YAWLAB_FUZZ)
  add_subdirectory(fuzz)
endif()
if(YAWLAB_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ is not built")
  endif()
endif()
