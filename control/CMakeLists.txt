# control: the controller interface and the actuators; the nominal model the controllers believe,
# the sideslip observer, the friction estimator, the MSMC upper layer with its coordination, the
# slip-controller lower layer, and the MAC baseline. Runs of a controller: sim/.
add_library(yawlab_control
  actuators.cc
  friction_estimator.cc
  mu_from_lateral_force.cc
  mac.cc
  msmc.cc
  nominal_model.cc
  observer.cc
  slip_controller.cc
)
yawlab_library_includes(yawlab_control)
target_link_libraries(yawlab_control PUBLIC yawlab_model)
yawlab_warnings(yawlab_control)
add_subdirectory(io)
