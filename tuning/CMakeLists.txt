# tuning: model fitting (Ceres), gain search (NLopt), the sliding-condition gain-bound verifier.
# The only target that links Ceres and NLopt.
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
add_library(yawlab_tuning
  cost.cc
  fit.cc
  tune.cc
  uncertainty.cc
  verify.cc
)
target_include_directories(yawlab_tuning PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(yawlab_tuning PUBLIC yawlab_control_io yawlab_control yawlab_model_io
                                           yawlab_model Ceres::ceres NLopt::nlopt)
yawlab_warnings(yawlab_tuning)
