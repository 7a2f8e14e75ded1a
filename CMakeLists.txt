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

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)

if(YAWLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings are errors on our own targets only (not on third-party headers, which are SYSTEM).
function(yawlab_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror -Wshadow
                                           -Wnon-virtual-dtor -Wno-unused-parameter)
endfunction()

# Where the shipped data lives, so every command runs with no arguments beyond the verb.
set(YAWLAB_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")
add_compile_definitions(YAWLAB_VERSION="${PROJECT_VERSION}")

add_subdirectory(model)
add_subdirectory(control)
add_subdirectory(tuning)
add_subdirectory(validation)
add_subdirectory(cli)

set(YAWLAB_TEST_LIBS yawlab_design yawlab_validation yawlab_tuning yawlab_control_io yawlab_control yawlab_model_io yawlab_model)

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
