# ctest's install_consumer (tests/CMakeLists.txt), run as
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -P consumer_test.cmake
# Installs the build into WORK_DIR/prefix, configures examples/consumer with only
# CMAKE_PREFIX_PATH=that prefix, builds and runs it on the installed data, runs the installed
# `yawlab simulate` on the same files (its scenario from the data it finds beside itself), and checks
# that the consumer's peak |beta| is metrics.json's peak_abs_beta_rad, digit for digit.
cmake_minimum_required(VERSION 3.20)
foreach(var BUILD_DIR SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "consumer_test.cmake: -D${var}=... is required")
  endif()
endforeach()

set(prefix "${WORK_DIR}/prefix")
set(consumer_build "${WORK_DIR}/consumer")
file(REMOVE_RECURSE "${WORK_DIR}")

# run(NAME COMMAND...): runs a command without YAWLAB_DATA_DIR, fails the test with its output if it
# fails, and leaves its stdout in NAME_out.
function(run name)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=YAWLAB_DATA_DIR ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${name} failed (${rc}):\n${ARGN}\n${out}\n${err}")
  endif()
  set(${name}_out "${out}" PARENT_SCOPE)
endfunction()

run(install ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
set(data "${prefix}/share/yawlab/data")
foreach(file include/control/io/controller_io.h include/sim/io/scenario_io.h
             lib/cmake/yawlab/yawlabConfig.cmake lib/cmake/yawlab/yawlabConfigVersion.cmake
             lib/libyawlab_control.a bin/yawlab libexec/yawlab/yawlab-verbs
             share/yawlab/data/scenarios/jturn_slippery.json)
  if(NOT EXISTS "${prefix}/${file}")
    message(FATAL_ERROR "cmake --install did not install ${file}")
  endif()
endforeach()

run(configure ${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/consumer" -B "${consumer_build}"
    "-DCMAKE_PREFIX_PATH=${prefix}")
run(build ${CMAKE_COMMAND} --build "${consumer_build}")
run(consumer "${consumer_build}/yawlab_consumer")
message(STATUS "consumer:\n${consumer_out}")
if(NOT consumer_out MATCHES "peak \\|beta\\| ([^ ]+) rad")
  message(FATAL_ERROR "the consumer printed no peak |beta|:\n${consumer_out}")
endif()
set(consumer_peak "${CMAKE_MATCH_1}")

# The installed command finds its verbs program (the verbs other than simulate and compare).
run(verbs_program "${prefix}/bin/yawlab" verify --help)

# The installed command, no --scenario: its default scenario must come from the installed data.
set(controller "${data}/controllers/msmc_default.json")
run(simulate "${prefix}/bin/yawlab" simulate --controller "${controller}" --out "${WORK_DIR}/sim")
if(NOT simulate_out MATCHES "scenario +jturn_slippery \\(${data}/scenarios/jturn_slippery.json\\)")
  message(FATAL_ERROR "the installed yawlab did not use the installed data:\n${simulate_out}")
endif()
file(READ "${WORK_DIR}/sim/metrics.json" metrics)
if(NOT metrics MATCHES "\"peak_abs_beta_rad\": ([^,\n]+)")
  message(FATAL_ERROR "no peak_abs_beta_rad in ${WORK_DIR}/sim/metrics.json")
endif()
set(simulate_peak "${CMAKE_MATCH_1}")
if(NOT consumer_peak STREQUAL simulate_peak)
  message(FATAL_ERROR "peak |beta|: the consumer printed ${consumer_peak} rad, "
                      "yawlab simulate wrote ${simulate_peak} rad")
endif()
message(STATUS "peak |beta| ${consumer_peak} rad from both the consumer and yawlab simulate")
