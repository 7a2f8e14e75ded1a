# model: the 8-DOF vehicle, the Dugoff tire, the 2-DOF reference, integrators and road friction.
# Needs nothing but the standard library (and Eigen headers). Scenarios and the simulator: sim/.
add_library(yawlab_model
  reference_model.cc
)
yawlab_library_includes(yawlab_model)
target_link_libraries(yawlab_model PUBLIC Eigen3::Eigen)
yawlab_warnings(yawlab_model)

add_subdirectory(io)
