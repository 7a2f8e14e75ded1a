# cli: the yawlab command (thin: parses arguments, calls the libraries).
add_executable(yawlab
  args.cc
  compare_command.cc
  fit_command.cc
  interrupt.cc
  main.cc
  montecarlo_command.cc
  simulate_command.cc
  suite_command.cc
  tune_command.cc
  verify_command.cc
)
target_include_directories(yawlab PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(yawlab PRIVATE yawlab_design yawlab_validation yawlab_tuning yawlab_control_io yawlab_control yawlab_model_io)
# Its data (cli/main.cc DataDir): YAWLAB_DATA_DIR in the environment, else the installed data beside
# the binary (<prefix>/bin/../share/yawlab/data), else the source tree's (a build-tree binary).
file(RELATIVE_PATH data_from_binary "/${CMAKE_INSTALL_BINDIR}" "/${YAWLAB_INSTALL_DATADIR}")
target_compile_definitions(yawlab PRIVATE YAWLAB_DATA_DIR="${YAWLAB_DATA_DIR}"
                                          YAWLAB_DATA_DIR_FROM_BINARY="${data_from_binary}")
yawlab_warnings(yawlab)
