#include "cli/simulation_run.h"

#include <memory>

#include "model/io/vehicle_io.h"
#include "sim/io/scenario_io.h"

namespace yawlab::cli {

SimulationRun LoadSimulationFiles(const std::string& scenario_file,
                                  const std::string& controller_file,
                                  const std::optional<std::string>& vehicle_file) {
  SimulationRun run;
  run.scenario = LoadScenario(scenario_file);
  if (vehicle_file) {
    run.scenario = WithVehicle(run.scenario, LoadVehicle(*vehicle_file), *vehicle_file);
  }
  run.controller = LoadControllerSpec(controller_file, ProvenanceRead::kCheckOnly);
  return run;
}

void RunLoadedSimulation(SimulationRun* run, TraceSink* trace_sink) {
  SimulationOptions options;
  options.actuator_limits = run->controller.limits;
  options.trace_sink = trace_sink;
  const std::unique_ptr<Controller> controller = MakeController(run->controller);
  run->result = Simulate(run->scenario, controller.get(), options);
  run->result.controller_name = run->controller.name;
}

SimulationRun RunSimulationFiles(const std::string& scenario_file,
                                 const std::string& controller_file,
                                 const std::optional<std::string>& vehicle_file) {
  SimulationRun run = LoadSimulationFiles(scenario_file, controller_file, vehicle_file);
  RunLoadedSimulation(&run);
  return run;
}

}  // namespace yawlab::cli
