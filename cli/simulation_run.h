// One `yawlab simulate` run from its files, writing nothing: the command writes trace.csv and
// metrics.json from it (sim/io/run_outputs.h), the Python module returns the same trace and metrics
// (python/). Throws InputError for a bad file (naming the file and the key).
#pragma once

#include <optional>
#include <string>

#include "control/io/controller_io.h"
#include "sim/scenario.h"
#include "sim/simulator.h"

namespace yawlab::cli {

struct SimulationRun {
  Scenario scenario;  // as run: with the vehicle file's nominal vehicle when one was given
  ControllerSpec controller;
  SimulationResult result;  // result.controller_name: the controller file's name
};

// The scenario file, the controller file ("none": the uncontrolled car) with its actuator limits,
// and, when given, a vehicle file replacing the scenario's nominal vehicle (plant factors still
// apply).
SimulationRun RunSimulationFiles(const std::string& scenario_file,
                                 const std::string& controller_file,
                                 const std::optional<std::string>& vehicle_file);

// The same in two steps: the files read (result still empty), then the run. With a trace sink the
// trace rows go to it (SimulationOptions::trace_sink) and run->result.trace stays empty.
SimulationRun LoadSimulationFiles(const std::string& scenario_file,
                                  const std::string& controller_file,
                                  const std::optional<std::string>& vehicle_file);
void RunLoadedSimulation(SimulationRun* run, TraceSink* trace_sink = nullptr);

}  // namespace yawlab::cli
