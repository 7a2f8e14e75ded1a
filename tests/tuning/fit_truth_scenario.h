// The "true" car of the fit tests' synthetic logs and the settings of their runs: Table 1
// (data/vehicles/paper_sedan.json) with cornering stiffness x0.9 and yaw inertia x1.1, 1 ms steps
// (controller too), a 10 ms log.
#pragma once

#include <string>

#include "model/io/vehicle_io.h"
#include "sim/scenario.h"

namespace yawlab::test {

inline Scenario FitTruthScenario(const std::string& name, double speed_mps, double mu,
                                 double duration_s, const SteeringProfile& steering) {
  Scenario s;
  s.name = name;
  s.vehicle = LoadVehicle(std::string(YAWLAB_DATA_DIR) + "/vehicles/paper_sedan.json");
  s.plant_factors = {{"cornering_stiffness_N_per_rad", 0.9}, {"yaw_inertia_kgm2", 1.1}};
  s.initial_speed_mps = speed_mps;
  s.friction.mu = mu;
  s.duration_s = duration_s;
  s.dt_s = 0.001;
  s.controller_dt_s = 0.001;
  s.log_dt_s = 0.01;
  s.steering = steering;
  return s;
}

}  // namespace yawlab::test
