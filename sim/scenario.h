// A scenario: which car, which plant it really is, on which road, with which steering, for how
// long and at which step sizes. Loaded from data/scenarios/*.json by sim/io/scenario_io.h.
//
// The plant differs from the controller's nominal vehicle by multiplicative factors on named
// vehicle fields (docs/validation.md, "The paper's scenarios": the paper's +10 % mass, +15 % yaw
// inertia, -15 % tire stiffness are mass_kg and sprung_mass_kg x 1.10, yaw_inertia_kgm2 x 1.15, and
// each axle's front_/rear_cornering_stiffness_N_per_rad and front_/rear_longitudinal_stiffness_N x
// 0.85).
#pragma once

#include <map>
#include <string>

#include "model/road.h"
#include "model/vehicle_params.h"
#include "sim/maneuver.h"

namespace yawlab {

// What the car's sensors add to the truth the controllers see (docs/controller.md, "What a
// controller sees"): white Gaussian noise (standard deviations) on each sample, and constant
// biases. Seeded, so runs are reproducible.
struct SensorModel {
  double yaw_rate_noise_radps = 0.0;
  double yaw_rate_bias_radps = 0.0;
  double ay_noise_mps2 = 0.0;
  double ay_bias_mps2 = 0.0;
  double ax_noise_mps2 = 0.0;
  double ax_bias_mps2 = 0.0;
  double speed_noise_mps = 0.0;
  double wheel_speed_noise_radps = 0.0;
  unsigned seed = 1;
  // Every noise and bias with its name in scenario files and its valid range (the loader's and
  // the uncertainty distributions' checks): v(name, value, min, max, unit).
  template <class V>
  void VisitFields(V&& v) {
    v("yaw_rate_noise_radps", yaw_rate_noise_radps, 0.0, 1.0, "rad/s");
    v("yaw_rate_bias_radps", yaw_rate_bias_radps, -1.0, 1.0, "rad/s");
    v("ay_noise_mps2", ay_noise_mps2, 0.0, 10.0, "m/s^2");
    v("ay_bias_mps2", ay_bias_mps2, -10.0, 10.0, "m/s^2");
    v("ax_noise_mps2", ax_noise_mps2, 0.0, 10.0, "m/s^2");
    v("ax_bias_mps2", ax_bias_mps2, -10.0, 10.0, "m/s^2");
    v("speed_noise_mps", speed_noise_mps, 0.0, 10.0, "m/s");
    v("wheel_speed_noise_radps", wheel_speed_noise_radps, 0.0, 100.0, "rad/s");
  }
  bool Active() const {
    return yaw_rate_noise_radps > 0 || yaw_rate_bias_radps != 0 || ay_noise_mps2 > 0 ||
           ay_bias_mps2 != 0 || ax_noise_mps2 > 0 || ax_bias_mps2 != 0 || speed_noise_mps > 0 ||
           wheel_speed_noise_radps > 0;
  }
};

struct Scenario {
  std::string name;
  std::string description;
  std::string source_file;  // where it was loaded from (for messages and reports)
  VehicleParamsd vehicle;   // nominal: what controllers and the reference model believe
  std::map<std::string, double> plant_factors;  // vehicle field name -> factor for the plant
  double initial_speed_mps = 22.0;
  FrictionMap friction;
  SteeringProfile steering;
  double duration_s = 8.0;
  double dt_s = 0.001;               // plant integration step (RK4)
  double controller_dt_s = 0.001;    // controller sample time (zero-order hold); multiple of dt_s
  double log_dt_s = 0.01;            // trace row spacing; multiple of dt_s
  double score_from_s = 1.0;         // metrics such as the yaw-rate RMS error start here
  double spin_beta_deg = 15.0;       // verdict `spun` when |beta| exceeds this
  double terminate_beta_deg = 90.0;  // the run ends (status `spun`) beyond this sideslip
  double drive_torque_Nm = 0.0;      // per driven wheel; 0 = coasting, as in the paper
  SensorModel sensors;               // noise and bias on what the controllers measure

  // The plant: the nominal vehicle with plant_factors applied.
  VehicleParamsd Plant() const;
};

// Multiplies the named fields of `params` by their factors; throws std::invalid_argument naming an
// unknown field.
VehicleParamsd ApplyFactors(const VehicleParamsd& params,
                            const std::map<std::string, double>& factors);

}  // namespace yawlab
