# sim: what a run is and how it is run. The scenario (a nominal vehicle, its plant, the road and
# the steering), the steering profiles, the closed-loop simulator that steps the 8-DOF model with
# a controller (and optionally a driver), and the metrics of a run. Sits above the model and the
# controllers, and below tuning and validation, which run scenarios.
add_library(yawlab_sim
  maneuver.cc
  metrics.cc
  scenario.cc
  simulator.cc
)
yawlab_library_includes(yawlab_sim)
target_link_libraries(yawlab_sim PUBLIC yawlab_control yawlab_model)
yawlab_warnings(yawlab_sim)
yawlab_uses_fmt(yawlab_sim)

add_subdirectory(io)
