# tuning: model fitting (Ceres), gain search (NLopt), the sliding-condition gain-bound verifier.
# The only target that links Ceres and NLopt.
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
# Uncertainty sets are a library of their own (no Ceres, no NLopt): the fuzz build instruments
# their loader without compiling the fitter.
add_library(yawlab_uncertainty uncertainty.cc distributions.cc)
yawlab_library_includes(yawlab_uncertainty)
target_link_libraries(yawlab_uncertainty PUBLIC yawlab_sim yawlab_model_io yawlab_model)
yawlab_warnings(yawlab_uncertainty)
yawlab_uses_fmt(yawlab_uncertainty)

# Runs spread over threads and MPI ranks (parallel_map.h); MPI stays inside parallel_map.cc.
add_library(yawlab_parallel parallel_map.cc)
yawlab_library_includes(yawlab_parallel)
find_package(Threads REQUIRED)
target_link_libraries(yawlab_parallel PUBLIC Threads::Threads)
if(YAWLAB_HAVE_MPI)
  target_compile_definitions(yawlab_parallel PRIVATE YAWLAB_HAVE_MPI)
  # Not for a target whose property YAWLAB_WITHOUT_MPI is set: the statically linked command
  # (cli/), whose verbs never call parallel_map.cc and could not link Open MPI's shared libraries.
  target_link_libraries(yawlab_parallel
                        PRIVATE $<$<NOT:$<BOOL:$<TARGET_PROPERTY:YAWLAB_WITHOUT_MPI>>>:MPI::MPI_CXX>)
endif()
yawlab_warnings(yawlab_parallel)
yawlab_uses_fmt(yawlab_parallel)

add_library(yawlab_tuning
  cost.cc
  fit.cc
  fit_data_checks.cc
  fit_prepare.cc
  fit_quality.cc
  fit_report.cc
  fit_synthetic.cc
  fit_trace.cc
  tune.cc
  verify.cc
  verify_point.cc
  verify_report.cc
)
yawlab_library_includes(yawlab_tuning)
target_link_libraries(yawlab_tuning PUBLIC yawlab_parallel yawlab_uncertainty yawlab_sim_io yawlab_sim
                                           yawlab_control_io yawlab_control yawlab_model_io yawlab_model
                                           Ceres::ceres NLopt::nlopt)
yawlab_warnings(yawlab_tuning)
yawlab_uses_fmt(yawlab_tuning)

# Requirement-driven design (`yawlab tune --spec`): the spec loader and the standards evaluation.
# A target of its own because it runs the standard tests of yawlab_validation, which itself
# links yawlab_tuning (so yawlab_tuning stays free of validation).
add_library(yawlab_design design_spec.cc standards_evaluation.cc)
yawlab_library_includes(yawlab_design)
target_link_libraries(yawlab_design PUBLIC yawlab_validation yawlab_tuning)
yawlab_warnings(yawlab_design)
yawlab_uses_fmt(yawlab_design)
