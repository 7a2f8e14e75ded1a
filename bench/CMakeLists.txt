# Google Benchmark programs. Speed is measured here, never in unit tests.
add_executable(yawlab_bench
  fit_bench.cc
  montecarlo_bench.cc
  simulate_bench.cc
  design_bench.cc
  tune_bench.cc
)
target_include_directories(yawlab_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(yawlab_bench PRIVATE yawlab_commands yawlab_design yawlab_validation yawlab_tuning yawlab_control_io yawlab_control yawlab_model_io
                                           benchmark::benchmark benchmark::benchmark_main)
# BM_SimulateProcessVsInProcess runs the command.
target_compile_definitions(yawlab_bench PRIVATE YAWLAB_DATA_DIR="${YAWLAB_DATA_DIR}"
                                                YAWLAB_BINARY="$<TARGET_FILE:yawlab>")
add_dependencies(yawlab_bench yawlab)
yawlab_warnings(yawlab_bench)
