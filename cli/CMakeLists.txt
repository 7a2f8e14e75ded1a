# cli: the yawlab command (thin: parses arguments, calls the libraries). The verbs are libraries, so
# that the Python module (python/) runs the very code the command runs:
#   yawlab_commands_light  simulate and compare (no MPI, Ceres or NLopt) and the command-line driver
#   yawlab_commands        every verb
# The command links only the first; the others reach it through the module yawlab_verbs, which it
# loads (dlopen) for them alone, so that `yawlab simulate` loads none of their shared libraries.
add_library(yawlab_commands_light STATIC
  args.cc
  command_line.cc
  compare_command.cc
  data_dir.cc
  simulate_command.cc
  simulation_run.cc
)
target_include_directories(yawlab_commands_light PUBLIC ${PROJECT_SOURCE_DIR})
find_package(CLI11 CONFIG REQUIRED)  # cli/args.cc only: parsing and --help
target_link_libraries(yawlab_commands_light PRIVATE CLI11::CLI11)
target_link_libraries(yawlab_commands_light PUBLIC yawlab_validation yawlab_sim_io yawlab_sim
                                                   yawlab_control_io yawlab_control yawlab_model_io)
# Its data (cli/data_dir.cc DataDir): YAWLAB_DATA_DIR in the environment, else the installed data
# beside the binary (<prefix>/bin/../share/yawlab/data), else the source tree's (a build-tree binary).
file(RELATIVE_PATH data_from_binary "/${CMAKE_INSTALL_BINDIR}" "/${YAWLAB_INSTALL_DATADIR}")
target_compile_definitions(yawlab_commands_light PRIVATE YAWLAB_DATA_DIR="${YAWLAB_DATA_DIR}"
                                                         YAWLAB_DATA_DIR_FROM_BINARY="${data_from_binary}")
yawlab_warnings(yawlab_commands_light)
yawlab_uses_fmt(yawlab_commands_light)

add_library(yawlab_commands STATIC
  fit_command.cc
  interrupt.cc
  montecarlo_command.cc
  run_verb.cc
  suite_command.cc
  tune_command.cc
  verify_command.cc
)
target_link_libraries(yawlab_commands PUBLIC yawlab_commands_light yawlab_design yawlab_validation
                                             yawlab_tuning yawlab_sim_io yawlab_sim yawlab_control_io
                                             yawlab_control yawlab_model_io)
yawlab_warnings(yawlab_commands)
yawlab_uses_fmt(yawlab_commands)

# The verbs module: the static libraries' symbols stay inside it (only yawlab_verbs_main is seen).
set(YAWLAB_INSTALL_MODULEDIR "${CMAKE_INSTALL_LIBDIR}/yawlab")
add_library(yawlab_verbs MODULE verbs_module.cc)
target_link_libraries(yawlab_verbs PRIVATE yawlab_commands)
target_link_options(yawlab_verbs PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(yawlab_verbs PROPERTIES CXX_VISIBILITY_PRESET hidden)
yawlab_warnings(yawlab_verbs)
install(TARGETS yawlab_verbs LIBRARY DESTINATION ${YAWLAB_INSTALL_MODULEDIR})

add_executable(yawlab main.cc)
# --as-needed: the shared libraries the light verbs' objects do not call (MPI's, Ceres's) are not
# recorded, so they are not loaded.
target_link_libraries(yawlab PRIVATE yawlab_commands_light ${CMAKE_DL_LIBS})
target_link_options(yawlab PRIVATE -Wl,--as-needed)
# The C++ runtime linked in: loading and relocating libstdc++.so and libgcc_s.so was ~2 ms of the
# whole `yawlab simulate` (docs/model.md, "Speed"). The command exports none of its
# symbols, so the verbs module, when loaded, uses the shared libstdc++ its libraries need and
# everything C++ stays on its side of yawlab_verbs_main(argc, argv). Not with the sanitizers,
# whose runtimes expect the shared C++ runtime.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT YAWLAB_SANITIZE)
  target_link_options(yawlab PRIVATE -static-libstdc++ -static-libgcc)
  # ... and not position-independent: as a PIE, each start relocated the runtime's vtables and
  # tables (3 500 relocations, every page of them copied on write), 0.7 ms of it. The libraries
  # and the verbs module keep their addresses randomised; the command's own code does not.
  target_link_options(yawlab PRIVATE -no-pie)
endif()
# No build-tree RUNPATH: the libraries it names (MPI's folder, and an empty entry, the current
# folder) are those of libraries --as-needed dropped, and the loader would search them for libc
# and libm first. The verbs module has its own.
set_target_properties(yawlab PROPERTIES SKIP_BUILD_RPATH ON)
file(RELATIVE_PATH module_from_binary "/${CMAKE_INSTALL_BINDIR}" "/${YAWLAB_INSTALL_MODULEDIR}")
target_compile_definitions(yawlab PRIVATE YAWLAB_VERBS_MODULE="$<TARGET_FILE_NAME:yawlab_verbs>"
                                          YAWLAB_VERBS_MODULE_FROM_BINARY="${module_from_binary}")
add_dependencies(yawlab yawlab_verbs)
yawlab_warnings(yawlab)
yawlab_uses_fmt(yawlab)
