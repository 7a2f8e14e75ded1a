# control: the controller interface, actuators, metrics and the closed-loop simulation.
add_library(yawlab_control
  actuators.cc
  metrics.cc
  simulator.cc
)
target_include_directories(yawlab_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(yawlab_control PUBLIC yawlab_model)
yawlab_warnings(yawlab_control)
