# validation: run outputs (trace, metrics, summaries), plots and reports, the signal tools, the
# standard tests (FMVSS 126, ISO 3888, ISO 7401 / 4138), the suite and the Monte Carlo study.
add_library(yawlab_validation
  comparison.cc
  driver_model.cc
  fmvss126.cc
  iso3888.cc
  iso7401.cc
  lq_preview_driver.cc
  montecarlo.cc
  montecarlo_output.cc
  montecarlo_stats.cc
  plot.cc
  report_cells.cc
  signal.cc
  smoothest_line.cc
  suite.cc
  suite_csv.cc
  suite_json.cc
  suite_markdown.cc
  suite_plots.cc
  suite_stages.cc
)
yawlab_library_includes(yawlab_validation)
target_link_libraries(yawlab_validation PUBLIC yawlab_parallel yawlab_uncertainty yawlab_sim_io yawlab_sim
                                               yawlab_control_io yawlab_control yawlab_model_io
                                               nlohmann_json::nlohmann_json)
yawlab_warnings(yawlab_validation)
yawlab_uses_fmt(yawlab_validation)
