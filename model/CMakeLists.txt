# model: the 8-DOF vehicle, the Dugoff tire, the 2-DOF reference, integrators, road friction,
# steering profiles and scenarios. Needs nothing but the standard library (and Eigen headers).
add_library(yawlab_model
  maneuver.cc
  reference_model.cc
  scenario.cc
)
target_include_directories(yawlab_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(yawlab_model PUBLIC Eigen3::Eigen)
yawlab_warnings(yawlab_model)

add_subdirectory(io)
