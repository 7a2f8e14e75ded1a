// Scenario files (data/scenarios/*.json): which vehicle, which plant, which road, which steering,
// how long and at which steps. Every key is checked strictly (json_reader.h); units are in the key
// names. The format:
//
//   name               string, required
//   description        string, optional
//   vehicle            path of a vehicle file relative to the scenario file's folder (or an
//                      embedded vehicle object, vehicle_io.h), required
//   plant_factors      optional object {vehicle field name: factor in [0.1, 10]} (an old single
//                      tire key, cornering_stiffness_N_per_rad or longitudinal_stiffness_N,
//                      sets the factor of both axles' fields); the plant (factors applied) must
//                      pass the same range and physics checks as a vehicle file
//   initial_speed_mps  (0.5, 80]
//   friction           {"type": "uniform", "friction_coefficient"}
//                      {"type": "time_step", "friction_coefficient", "friction_after",
//                       "switch_time_s"}
//                      {"type": "zones", "zones": [{"start_x_m", "friction_coefficient"}, ...]}
//                      (start_x_m strictly increasing); each with an optional "right_side_factor"
//                      (split-mu, default 1, [0.05, 20]); every mu in [0.05, 1.5]
//   steering           {"type": ..., amplitudes "amplitude_sw_deg" in [-720, 720]}:
//                      ramp: start_s, end_s (> start_s), amplitude_sw_deg
//                      step: start_s, amplitude_sw_deg, rate_deg_per_s (default 0 = instant)
//                      sine: start_s, amplitude_sw_deg, period_s, cycles (default 1)
//                      paper_dlc: start_s, amplitude_sw_deg, period_s, pause_s
//                      sine_with_dwell: start_s, amplitude_sw_deg, frequency_hz (default 0.7),
//                        dwell_s (default 0.5)
//                      increasing: start_s, rate_deg_per_s (non-zero), amplitude_sw_deg (cap,
//                        default 0 = none)
//                      table: csv (relative to the scenario file; columns t_s, steer_sw_deg)
//   duration_s         [0.01, 600]
//   dt_s               default 0.001, [1e-5, 0.01]
//   controller_dt_s    default dt_s; an integer multiple of dt_s
//   log_dt_s           default 0.01; an integer multiple of dt_s
//   score_from_s       default 1, [0, duration_s)
//   spin_beta_deg      default 15, [0.1, 90]
//   terminate_beta_deg default 90, [spin_beta_deg, 180]
//   drive_torque_Nm    default 0, [-5000, 5000] per driven wheel
//   sensors            optional {yaw_rate_noise_radps, yaw_rate_bias_radps, ay_noise_mps2,
//                      ay_bias_mps2, ax_noise_mps2, ax_bias_mps2, speed_noise_mps,
//                      wheel_speed_noise_radps, seed}: white noise (standard deviations) and
//                      biases on what the controllers measure (sim/scenario.h SensorModel)
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "model/io/errors.h"
#include "sim/scenario.h"

namespace yawlab {

// Loads a scenario file (and the vehicle file and steering table it refers to). Throws InputError
// naming the file at fault (the scenario, or the vehicle or CSV file it refers to) and the key
// path or line. Scenario::source_file is `path`.
Scenario LoadScenario(const std::string& path);

// Reads a scenario object as if it were the content of `file` (relative paths resolve against
// `file`'s folder).
Scenario ReadScenario(const nlohmann::json& value, const std::string& file);

// The scenario file of `scenario`, self-contained: the nominal vehicle embedded as an object, every
// key written (defaults too), numbers in nlohmann's shortest round-trip form, so that
// ReadScenario of it gives back the same values bit for bit (and the same run). A table steering
// profile refers to `table_csv` (relative to the written file's folder), which the caller writes
// with SteeringTableCsv. The sensors block is written only when a noise or bias is set.
nlohmann::json ScenarioToJson(const Scenario& scenario, const std::string& table_csv = "");
// The steering table of a `table` profile as a CSV file (t_s, steer_sw_deg), numbers exact.
std::string SteeringTableCsv(const SteeringProfile& steering);

// `scenario` with another nominal vehicle (`yawlab ... --vehicle FILE`): its plant_factors still
// apply. Throws InputError naming `vehicle_file` when the resulting plant is physically
// impossible (the checks of a vehicle file).
Scenario WithVehicle(const Scenario& scenario, const VehicleParamsd& vehicle,
                     const std::string& vehicle_file);

}  // namespace yawlab
