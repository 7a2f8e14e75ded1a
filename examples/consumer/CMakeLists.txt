# A program of your own that uses an installed yawlab (docs/install.md):
#   cmake --install build --prefix /tmp/p
#   cmake -S examples/consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=/tmp/p
#   cmake --build /tmp/consumer && /tmp/consumer/yawlab_consumer
cmake_minimum_required(VERSION 3.20)
project(yawlab_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(yawlab CONFIG REQUIRED)

add_executable(yawlab_consumer main.cc)
# control_io loads controller files, model_io scenario files; control has the simulator.
target_link_libraries(yawlab_consumer PRIVATE yawlab::sim yawlab::sim_io yawlab::control_io)
# The default scenario and controller: the installed data.
target_compile_definitions(yawlab_consumer PRIVATE YAWLAB_INSTALLED_DATA_DIR="${yawlab_DATA_DIR}")
