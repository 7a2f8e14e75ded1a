// Controller files (data/controllers/*.json): which controller, its gains, coordination, lower
// layer, observer and actuator limits. Every key is optional except `type`, and takes the default
// of the config structs (control/msmc.h, control/mac.h) when absent; unknown keys, wrong types and
// out-of-range values are errors naming the file and the key path (json_reader.h). The format:
//
//   type                 "msmc" | "mac"
//   name, description    strings
//   friction_belief      "estimated" (default: control/friction_estimator.h), "true" (the
//                        scenario's mu, as in the paper) or a fixed number in [0.05, 1.5]
//   friction_estimator   {initial_mu, max_mu, min_mu, saturation_share, min_slip_angle_rad,
//                         fall_time_constant_s, rise_time_constant_s,
//                         used_friction_time_constant_s}
//   reference_time_constant_s
//   actuators            {afs_max_deg, afs_rate_max_deg_per_s, brake_max_Nm,
//                         brake_rate_max_Nm_per_s}
//   phase_plane          {boundary ("vehicle" | "fixed"), beta_dot_coefficient_s,
//                         beta_coefficient (used when "fixed"), chi_low, chi_high,
//                         rho_fixed (absent/null, 0 = AFS only, 1 = DYC only)}
//   slip_controller      {k3_per_s, phi3, max_brake_slip, slip_filter_time_constant_s,
//                         min_yaw_moment_Nm, max_front_brake_slip, front_share_oversteer,
//                         front_share_understeer}
//   observer             {beta_source ("observer" | "truth"), blend_time_constant_s,
//                         yaw_accel_time_constant_s, min_speed_mps, saturation_weighting}
//   msmc only:  reference_roll_steer (bool, default false: model/reference_model.h),
//               reference_dynamics ("first_order" (default, the paper's) | "bicycle"),
//               coordination ("paper" | "bounded_beta" | "full"), gain_placement ("inside" |
//               "outside"), upper_layer {k1_radps, k2_radps2, phi1_rad, phi2_radps,
//               sideslip_channel ("yaw_rate" | "lateral_force"), oversteer_deadband_share,
//               understeer_deadband_share, brake_engage_radps, brake_release_ratio,
//               yaw_rate_filter_time_constant_s}, allocation {beta_weight, epsilon,
//               dyc_reference_force_N}
//   mac only:   allocation_mode ("weighted" | "paper" | "full"), adaptation
//   {gamma_front_per_rad2_s,
//               gamma_rear_per_rad2_s, normalisation_per_rad2, min/max_stiffness_factor,
//               min_excitation_rad, k_beta_per_s, k_r_per_s, yaw_rate_filter_time_constant_s},
//               allocation {beta_weight, epsilon, dyc_reference_force_N} (control/mac.h)
//   provenance           any object (written by `yawlab tune`; kept, not interpreted)
//
// The numeric fields are listed once (VisitNumbers) so that loading, saving and the tuner's
// decision vector ("upper_layer.k1_radps", ...) share one list.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "control/actuators.h"
#include "control/controller.h"
#include "control/mac.h"
#include "control/msmc.h"

namespace yawlab {

struct ControllerSpec {
  std::string type = "none";  // "none", "msmc", "mac"
  std::string name = "none";
  std::string description;
  std::string file;  // where it was loaded from ("" for built-in)
  MsmcConfig msmc;
  MacConfig mac;
  ActuatorLimits limits;      // the plant's actuators for runs with this controller
  nlohmann::json provenance;  // null unless the file had one
};

// Numeric field of a spec: dotted path in the file, its value, range and unit.
struct SpecField {
  const char* path;
  double* value;
  double min;
  double max;
  const char* unit;
};

// Every numeric field of `spec` that its type uses, in file order.
std::vector<SpecField> NumericFields(ControllerSpec* spec);

// What makes a spec unloadable beyond single keys' ranges (chi_low < chi_high, min_mu <=
// initial_mu <= max_mu): "" when none, else the message naming the key. The loader and the tuner
// (whose decision vector can cross those lines) both use it.
std::string ControllerSpecProblem(const ControllerSpec& spec);

// "none" (the uncontrolled car) or a path to a controller file.
ControllerSpec LoadControllerSpec(const std::string& name_or_path);
nlohmann::json ControllerSpecToJson(const ControllerSpec& spec);
// A fresh controller for one run (controllers keep state).
std::unique_ptr<Controller> MakeController(const ControllerSpec& spec);

}  // namespace yawlab
