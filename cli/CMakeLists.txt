# cli: the yawlab command (thin: parses arguments, calls the libraries). The verbs are libraries, so
# that the Python module (python/) runs the very code the command runs:
#   yawlab_commands_light  simulate and compare (no MPI, Ceres or NLopt) and the command-line driver
#   yawlab_commands        every verb
# The command links only the first; the others run in the program yawlab-verbs, by which the
# command replaces itself (exec) for them alone, so that `yawlab simulate` loads none of their
# shared libraries.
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

# The verbs program: installed in PREFIX/libexec/yawlab, off the PATH.
set(YAWLAB_INSTALL_VERBSDIR "${CMAKE_INSTALL_LIBEXECDIR}/yawlab")
add_executable(yawlab_verbs verbs_main.cc)
set_target_properties(yawlab_verbs PROPERTIES OUTPUT_NAME yawlab-verbs)
target_link_libraries(yawlab_verbs PRIVATE yawlab_commands)
yawlab_warnings(yawlab_verbs)
install(TARGETS yawlab_verbs RUNTIME DESTINATION ${YAWLAB_INSTALL_VERBSDIR})

add_executable(yawlab main.cc)
target_link_libraries(yawlab PRIVATE yawlab_commands_light)
# Linked statically, with the C++ and C runtimes: loading and relocating libstdc++ and libgcc_s
# was ~2 ms of the whole `yawlab simulate`, libc and libm with the dynamic loader's own work
# another ~0.9 ms (docs/model.md, "Speed"). Its objects call no MPI function (simulate and compare
# run on threads), so it links none (tuning/CMakeLists.txt, YAWLAB_WITHOUT_MPI). Not with the
# sanitizers, whose runtimes need a dynamic executable, nor with a compiler other than GCC: then
# --as-needed keeps the shared libraries the light verbs do not call (Ceres's) unrecorded, so they
# are not loaded either. --gc-sections drops the functions it never reaches: text 3.30 -> 2.64 MB,
# 9 page faults fewer and 0.4 ms off the whole `yawlab simulate` (docs/model.md, "Speed").
set_target_properties(yawlab PROPERTIES YAWLAB_WITHOUT_MPI ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT YAWLAB_SANITIZE)
  target_link_options(yawlab PRIVATE -static -Wl,--gc-sections)
else()
  target_link_options(yawlab PRIVATE -Wl,--as-needed)
endif()
file(RELATIVE_PATH verbs_from_binary "/${CMAKE_INSTALL_BINDIR}" "/${YAWLAB_INSTALL_VERBSDIR}")
target_compile_definitions(yawlab PRIVATE YAWLAB_VERBS_PROGRAM="$<TARGET_FILE_NAME:yawlab_verbs>"
                                          YAWLAB_VERBS_PROGRAM_FROM_BINARY="${verbs_from_binary}")
# No build-tree RUNPATH (the dynamic, sanitized build): every yawlab library is a static archive.
set_target_properties(yawlab PROPERTIES SKIP_BUILD_RPATH ON)
add_dependencies(yawlab yawlab_verbs)
yawlab_warnings(yawlab)
yawlab_uses_fmt(yawlab)
