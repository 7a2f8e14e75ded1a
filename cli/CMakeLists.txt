# cli: the yawlab command (thin: parses arguments, calls the libraries). The verbs are a library of
# their own, yawlab_commands, so that the Python module (python/) runs the very code the command
# runs; the command itself is main.cc.
add_library(yawlab_commands STATIC
  args.cc
  compare_command.cc
  data_dir.cc
  fit_command.cc
  interrupt.cc
  montecarlo_command.cc
  run_verb.cc
  simulate_command.cc
  simulation_run.cc
  suite_command.cc
  tune_command.cc
  verify_command.cc
)
target_include_directories(yawlab_commands PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(yawlab_commands PUBLIC yawlab_design yawlab_validation yawlab_tuning yawlab_control_io yawlab_control yawlab_model_io)
# Its data (cli/data_dir.cc DataDir): YAWLAB_DATA_DIR in the environment, else the installed data
# beside the binary (<prefix>/bin/../share/yawlab/data), else the source tree's (a build-tree binary).
file(RELATIVE_PATH data_from_binary "/${CMAKE_INSTALL_BINDIR}" "/${YAWLAB_INSTALL_DATADIR}")
target_compile_definitions(yawlab_commands PRIVATE YAWLAB_DATA_DIR="${YAWLAB_DATA_DIR}"
                                                   YAWLAB_DATA_DIR_FROM_BINARY="${data_from_binary}")
yawlab_warnings(yawlab_commands)

add_executable(yawlab main.cc)
target_link_libraries(yawlab PRIVATE yawlab_commands)
yawlab_warnings(yawlab)
