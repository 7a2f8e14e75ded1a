# sim/io: the scenario file loader, and the writers of a run's outputs (trace.csv, metrics.json,
# the printed summary).
add_library(yawlab_sim_io
  run_outputs.cc
  scenario_io.cc
)
yawlab_library_includes(yawlab_sim_io)
target_link_libraries(yawlab_sim_io PUBLIC yawlab_sim yawlab_model_io nlohmann_json::nlohmann_json)
yawlab_warnings(yawlab_sim_io)
yawlab_uses_fmt(yawlab_sim_io)
