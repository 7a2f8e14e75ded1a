# cli: the yawlab command (thin: parses arguments, calls the libraries).
add_executable(yawlab
  args.cc
  compare_command.cc
  fit_command.cc
  interrupt.cc
  main.cc
  simulate_command.cc
  suite_command.cc
  tune_command.cc
  verify_command.cc
)
target_include_directories(yawlab PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(yawlab PRIVATE yawlab_design yawlab_validation yawlab_tuning yawlab_control_io yawlab_control yawlab_model_io)
target_compile_definitions(yawlab PRIVATE YAWLAB_DATA_DIR="${YAWLAB_DATA_DIR}")
yawlab_warnings(yawlab)
