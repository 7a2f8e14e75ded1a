# validation: run outputs (trace, metrics, summaries), plots and reports; later the standard tests.
add_library(yawlab_validation
  comparison.cc
  driver_model.cc
  fmvss126.cc
  iso3888.cc
  iso7401.cc
  montecarlo.cc
  montecarlo_output.cc
  montecarlo_stats.cc
  plot.cc
  report.cc
  smoothest_line.cc
  suite.cc
)
yawlab_library_includes(yawlab_validation)
target_link_libraries(yawlab_validation PUBLIC yawlab_tuning yawlab_control_io yawlab_control yawlab_model_io
                                               nlohmann_json::nlohmann_json)
yawlab_warnings(yawlab_validation)
