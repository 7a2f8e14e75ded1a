// Uses an installed yawlab: loads a scenario and a controller file, runs the closed loop and prints
// the peak sideslip. usage: yawlab_consumer [SCENARIO.json [CONTROLLER.json|none]]
// (default: the installed jturn_slippery.json and msmc_default.json).
#include <charconv>
#include <iostream>
#include <memory>
#include <string>

#include "control/io/controller_io.h"
#include "model/io/errors.h"
#include "sim/io/scenario_io.h"
#include "sim/simulator.h"

int main(int argc, char** argv) {
  const std::string data = YAWLAB_INSTALLED_DATA_DIR;
  const std::string scenario_file = argc > 1 ? argv[1] : data + "/scenarios/jturn_slippery.json";
  const std::string controller_file = argc > 2 ? argv[2] : data + "/controllers/msmc_default.json";
  try {
    const yawlab::Scenario scenario = yawlab::LoadScenario(scenario_file);
    const yawlab::ControllerSpec spec = yawlab::LoadControllerSpec(controller_file);
    yawlab::SimulationOptions options;
    options.actuator_limits = spec.limits;  // the controller file's actuators, as `yawlab simulate`
    const std::unique_ptr<yawlab::Controller> controller = yawlab::MakeController(spec);
    const yawlab::SimulationResult result = yawlab::Simulate(scenario, controller.get(), options);
    // The shortest form that reads back the same double, as metrics.json writes it.
    char peak[32];
    const auto end = std::to_chars(peak, peak + sizeof peak, result.metrics.peak_abs_beta_rad);
    std::cout << "scenario " << scenario.name << ", controller " << spec.name << ": "
              << yawlab::RunStatusName(result.status) << "\n"
              << "peak |beta| " << std::string(peak, end.ptr) << " rad\n";
    return result.status == yawlab::RunStatus::kDiverged ? 1 : 0;
  } catch (const yawlab::InputError& e) {
    std::cerr << "yawlab_consumer: " << e.what() << "\n";
    return 2;
  }
}
