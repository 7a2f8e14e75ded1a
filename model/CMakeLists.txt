# model: the 8-DOF vehicle, the Dugoff tire, the 2-DOF reference, integrators, road friction,
# steering profiles and scenarios. Needs nothing but the standard library (and Eigen headers).
add_library(yawlab_model
  maneuver.cc
  reference_model.cc
  scenario.cc
)
yawlab_library_includes(yawlab_model)
target_link_libraries(yawlab_model PUBLIC Eigen3::Eigen)
yawlab_warnings(yawlab_model)

add_subdirectory(io)
