# libFuzzer targets, one per input file kind (fuzz/README.md). Built only with -DYAWLAB_FUZZ=ON and
# clang (`make fuzz` configures build-fuzz that way). Each target writes its input to a temporary
# file, calls the loader and accepts only InputError; anything else (another exception, a sanitizer
# report, a hang) is a bug.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "YAWLAB_FUZZ needs clang (libFuzzer): configure a fresh build folder with "
                      "CXX=clang++ (make fuzz does), not ${CMAKE_CXX_COMPILER_ID}")
endif()

# The loaders the targets call live in these libraries: instrument them for coverage and the
# sanitizers, so the fuzzer sees (and checks) the code under test, not only the harness. Anything
# that links them (the yawlab command, validation) gets the sanitizer runtime through INTERFACE.
set(YAWLAB_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all)
set(YAWLAB_FUZZ_INSTRUMENTED yawlab_model yawlab_model_io yawlab_control yawlab_control_io yawlab_sim
                             yawlab_sim_io yawlab_uncertainty)
foreach(lib ${YAWLAB_FUZZ_INSTRUMENTED})
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${YAWLAB_FUZZ_SANITIZERS}
                                        -fno-omit-frame-pointer)
  target_link_options(${lib} INTERFACE ${YAWLAB_FUZZ_SANITIZERS})
endforeach()

# Seed corpora, one folder per kind: the shipped files and the malformed corpus. Copied at configure
# time (re-run cmake after adding files) so that each target starts from its own kind only.
set(YAWLAB_MALFORMED_DIR "${PROJECT_SOURCE_DIR}/tests/data/malformed")
set(YAWLAB_FUZZ_SEED_DIR "${CMAKE_CURRENT_BINARY_DIR}/seeds")
set(YAWLAB_FUZZ_CORPUS_DIR "${CMAKE_CURRENT_BINARY_DIR}/corpus")
set(YAWLAB_FUZZ_ARTIFACT_DIR "${CMAKE_CURRENT_BINARY_DIR}/artifacts")

# yawlab_fuzz_target(NAME SOURCE DICT SEED_GLOB...): the executable fuzz_NAME and its seeds.
set(YAWLAB_FUZZ_NAMES "")
function(yawlab_fuzz_target name source dict)
  set(target fuzz_${name})
  add_executable(${target} ${source})
  yawlab_warnings(${target})
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer ${YAWLAB_FUZZ_SANITIZERS}
                                           -fno-omit-frame-pointer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer ${YAWLAB_FUZZ_SANITIZERS})
  target_link_libraries(${target} PRIVATE yawlab_uncertainty yawlab_sim_io yawlab_sim yawlab_control_io
                                          yawlab_control yawlab_model_io yawlab_model)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE YAWLAB_DATA_DIR="${YAWLAB_DATA_DIR}"
                                               YAWLAB_MALFORMED_DIR="${YAWLAB_MALFORMED_DIR}")
  file(GLOB seeds CONFIGURE_DEPENDS ${ARGN})
  file(REMOVE_RECURSE "${YAWLAB_FUZZ_SEED_DIR}/${name}")
  file(MAKE_DIRECTORY "${YAWLAB_FUZZ_SEED_DIR}/${name}" "${YAWLAB_FUZZ_CORPUS_DIR}/${name}")
  # Large regression files (the deeply nested ones) would raise libFuzzer's input length limit from
  # 4096 bytes to theirs, and slow every run; the malformed corpus test covers them.
  foreach(seed ${seeds})
    file(SIZE "${seed}" size)
    if(size LESS_EQUAL 16384)
      file(COPY "${seed}" DESTINATION "${YAWLAB_FUZZ_SEED_DIR}/${name}")
    endif()
  endforeach()
  set(YAWLAB_FUZZ_NAMES ${YAWLAB_FUZZ_NAMES} ${name} PARENT_SCOPE)
  set(YAWLAB_FUZZ_DICT_${name} "${dict}" PARENT_SCOPE)
endfunction()

set(json_dict "${CMAKE_CURRENT_SOURCE_DIR}/dict/json.dict")
yawlab_fuzz_target(vehicle vehicle_fuzzer.cc "${json_dict}"
                   "${YAWLAB_DATA_DIR}/vehicles/*.json" "${YAWLAB_MALFORMED_DIR}/vehicle_*.json")
yawlab_fuzz_target(scenario scenario_fuzzer.cc "${json_dict}"
                   "${YAWLAB_DATA_DIR}/scenarios/*.json" "${YAWLAB_MALFORMED_DIR}/scenario_*.json")
yawlab_fuzz_target(controller controller_fuzzer.cc "${json_dict}"
                   "${YAWLAB_DATA_DIR}/controllers/*.json")
yawlab_fuzz_target(uncertainty uncertainty_fuzzer.cc "${json_dict}"
                   "${YAWLAB_DATA_DIR}/uncertainty/*.json")
yawlab_fuzz_target(csv csv_fuzzer.cc ""
                   "${YAWLAB_DATA_DIR}/traces/*.csv" "${YAWLAB_MALFORMED_DIR}/trace_*.csv")

# Generated seeds for what no shipped file shows: every steering and friction type, every optional
# scenario key, an embedded vehicle, a steering table, and valid CSV files (data/traces may be
# empty). Without them the fuzzer would have to invent those keys byte by byte.
function(yawlab_fuzz_seed name file content)
  file(WRITE "${YAWLAB_FUZZ_SEED_DIR}/${name}/${file}" "${content}")
endfunction()
set(sedan_ref [=["vehicle": "../vehicles/paper_sedan.json"]=])
set(run_keys [=["initial_speed_mps": 20, "duration_s": 6]=])
yawlab_fuzz_seed(scenario gen_step_sensors.json "{\"name\": \"step\", \"description\": \"d\",
  ${sedan_ref}, ${run_keys}, \"dt_s\": 0.0005, \"controller_dt_s\": 0.001, \"log_dt_s\": 0.005,
  \"score_from_s\": 0.5, \"spin_beta_deg\": 20, \"terminate_beta_deg\": 60, \"drive_torque_Nm\": 50,
  \"friction\": {\"type\": \"uniform\", \"friction_coefficient\": 0.8, \"right_side_factor\": 0.5},
  \"steering\": {\"type\": \"step\", \"start_s\": 0.5, \"amplitude_sw_deg\": 30, \"rate_deg_per_s\": 500},
  \"sensors\": {\"yaw_rate_noise_radps\": 0.002, \"yaw_rate_bias_radps\": 0.001,
    \"ay_noise_mps2\": 0.05, \"ay_bias_mps2\": 0.02, \"ax_noise_mps2\": 0.05, \"ax_bias_mps2\": -0.02,
    \"speed_noise_mps\": 0.05, \"wheel_speed_noise_radps\": 0.1, \"seed\": 7}}\n")
yawlab_fuzz_seed(scenario gen_sine_zones.json "{\"name\": \"sine\", ${sedan_ref}, ${run_keys},
  \"friction\": {\"type\": \"zones\", \"zones\": [{\"start_x_m\": -10, \"friction_coefficient\": 1.0},
    {\"start_x_m\": 40, \"friction_coefficient\": 0.3}, {\"start_x_m\": 80, \"friction_coefficient\": 0.9}]},
  \"steering\": {\"type\": \"sine\", \"start_s\": 1, \"amplitude_sw_deg\": 60, \"period_s\": 2, \"cycles\": 1.5}}\n")
yawlab_fuzz_seed(scenario gen_dwell_time_step.json "{\"name\": \"dwell\", ${sedan_ref}, ${run_keys},
  \"friction\": {\"type\": \"time_step\", \"friction_coefficient\": 0.9, \"friction_after\": 0.2,
    \"switch_time_s\": 2},
  \"steering\": {\"type\": \"sine_with_dwell\", \"start_s\": 1, \"amplitude_sw_deg\": 100,
    \"frequency_hz\": 0.7, \"dwell_s\": 0.5}}\n")
yawlab_fuzz_seed(scenario gen_increasing.json "{\"name\": \"increasing\", ${sedan_ref}, ${run_keys},
  \"friction\": {\"type\": \"uniform\", \"friction_coefficient\": 1.0},
  \"steering\": {\"type\": \"increasing\", \"start_s\": 0.5, \"rate_deg_per_s\": 13.5, \"amplitude_sw_deg\": 270}}\n")
yawlab_fuzz_seed(scenario gen_table.json "{\"name\": \"table\", ${sedan_ref}, ${run_keys},
  \"friction\": {\"type\": \"uniform\", \"friction_coefficient\": 1.0},
  \"steering\": {\"type\": \"table\", \"csv\": \"steer_table.csv\"}}\n")
file(READ "${YAWLAB_DATA_DIR}/vehicles/paper_sedan.json" sedan)
yawlab_fuzz_seed(scenario gen_embedded_vehicle.json "{\"name\": \"embedded\", \"vehicle\": ${sedan},
  \"plant_factors\": {\"mass_kg\": 1.1, \"roll_inertia_kgm2\": 0.9}, ${run_keys},
  \"friction\": {\"type\": \"uniform\", \"friction_coefficient\": 0.5},
  \"steering\": {\"type\": \"ramp\", \"start_s\": 1, \"end_s\": 1.5, \"amplitude_sw_deg\": 80}}\n")
yawlab_fuzz_seed(csv gen_trace.csv "t_s,steer_sw_deg,delta_rw_rad,vx_mps,vy_mps,yaw_rate_radps,\
ax_mps2,ay_mps2,beta_rad,chi,rho,mu\n0,0,0,22.2,0,0,0,0,0,,,0.4\n0.01,1.5,0.0013,22.2,-0.001,0.002,\
-0.01,0.05,-4.5e-05,0.1,0.5,0.4\n0.02,3,0.0026,22.19,-0.003,0.006,-0.02,0.15,-1.35e-04,0.2,1,0.4\n")
string(ASCII 239 187 191 bom)
yawlab_fuzz_seed(csv gen_table_crlf_bom.csv "${bom}\"t_s\" , \"steer_sw_deg\"\r\n0,0\r\n1.5,90\r\n3,-90\r\n\r\n")

# fuzz-run: every target for FUZZ_SECONDS (environment or make variable, default 60) each, new
# inputs kept in corpus/NAME, crashes written to artifacts/; fails if any target failed.
set(runner "${CMAKE_CURRENT_BINARY_DIR}/run_fuzzers.sh")
set(script "#!/bin/sh\n# Generated by fuzz/CMakeLists.txt: runs every fuzz target (fuzz/README.md).\n")
string(APPEND script "seconds=\"\${FUZZ_SECONDS:-60}\"\nfailed=\"\"\n")
string(APPEND script "mkdir -p '${YAWLAB_FUZZ_ARTIFACT_DIR}'\n")
foreach(name ${YAWLAB_FUZZ_NAMES})
  set(dict_flag "")
  if(YAWLAB_FUZZ_DICT_${name})
    set(dict_flag "-dict='${YAWLAB_FUZZ_DICT_${name}}' ")
  endif()
  string(APPEND script
         "echo \"== fuzz_${name}: \${seconds} s\"\n"
         "'$<TARGET_FILE:fuzz_${name}>' -max_total_time=\"\${seconds}\" -timeout=10 "
         "-rss_limit_mb=2048 -print_final_stats=1 ${dict_flag}"
         "-artifact_prefix='${YAWLAB_FUZZ_ARTIFACT_DIR}/${name}-' "
         "'${YAWLAB_FUZZ_CORPUS_DIR}/${name}' '${YAWLAB_FUZZ_SEED_DIR}/${name}' "
         "|| failed=\"\${failed} fuzz_${name}\"\n")
endforeach()
string(APPEND script
       "if [ -n \"\${failed}\" ]; then\n"
       "  echo \"yawlab: fuzz targets failed:\${failed} (inputs in ${YAWLAB_FUZZ_ARTIFACT_DIR})\"\n"
       "  exit 1\nfi\n"
       "echo \"yawlab: every fuzz target ran \${seconds} s without a failure\"\n")
file(GENERATE OUTPUT "${runner}" CONTENT "${script}")

set(fuzz_targets "")
foreach(name ${YAWLAB_FUZZ_NAMES})
  list(APPEND fuzz_targets fuzz_${name})
endforeach()
add_custom_target(fuzz-targets DEPENDS ${fuzz_targets})
add_custom_target(fuzz-run
  COMMAND sh "${runner}"
  DEPENDS ${fuzz_targets}
  WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
  USES_TERMINAL
  COMMENT "Running the fuzz targets (FUZZ_SECONDS each)")
