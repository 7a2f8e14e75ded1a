#include "cli/simulation_run.h"

#include <memory>

#include "model/io/scenario_io.h"
#include "model/io/vehicle_io.h"

namespace yawlab::cli {

SimulationRun RunSimulationFiles(const std::string& scenario_file,
                                 const std::string& controller_file,
                                 const std::optional<std::string>& vehicle_file) {
  SimulationRun run;
  run.scenario = LoadScenario(scenario_file);
  if (vehicle_file) {
    run.scenario = WithVehicle(run.scenario, LoadVehicle(*vehicle_file), *vehicle_file);
  }
  run.controller = LoadControllerSpec(controller_file);
  SimulationOptions options;
  options.actuator_limits = run.controller.limits;
  const std::unique_ptr<Controller> controller = MakeController(run.controller);
  run.result = Simulate(run.scenario, controller.get(), options);
  run.result.controller_name = run.controller.name;
  return run;
}

}  // namespace yawlab::cli
