// Controller files (data/controllers/*.json): which controller, its gains, coordination, lower
// layer, observer and actuator limits. Every key is optional except `type`, and takes the default
// of the config structs (control/msmc.h, control/mac.h) when absent; unknown keys, wrong types and
// out-of-range values are errors naming the file and the key path (json_reader.h). The format:
//
//   type                 "msmc" | "mac" | a registered type (RegisterControllerType below)
//   name, description    strings
//   friction_belief      "estimated" (default: control/friction_estimator.h), "true" (the
//                        scenario's mu, as in the paper) or a fixed number in [0.05, 1.5]
//   friction_estimator   {initial_mu, max_mu, min_mu, saturation_share, min_slip_angle_rad,
//                         tracking_time_constant_s, rise_time_constant_s,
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
//               reserve_friction, reserve_yaw_decel_radps2, reserve_sideslip_rad,
//               reserve_time_constant_s, yaw_rate_filter_time_constant_s, afs_rate_share},
//               allocation {beta_weight, epsilon, dyc_reference_force_N}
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

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "control/actuators.h"
#include "control/controller.h"
#include "control/mac.h"
#include "control/msmc.h"
#include "model/io/json_reader.h"

namespace yawlab {

struct ControllerSpec {
  std::string type = "none";  // "none", "msmc", "mac" or a registered type
  std::string name = "none";
  std::string description;
  std::string file;  // where it was loaded from ("" for built-in)
  MsmcConfig msmc;
  MacConfig mac;
  ActuatorLimits limits;      // the plant's actuators for runs with this controller
  nlohmann::json provenance;  // null unless the file had one
  nlohmann::json settings;    // a registered type's own settings (null for msmc and mac)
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

// Whether a loaded spec keeps its file's provenance, for a caller that writes the spec back, or
// only checks it (valid JSON, an object) without building it, for one that runs the controller
// (docs/model.md, "Speed": the record is most of a tuned file).
enum class ProvenanceRead { kKeep, kCheckOnly };

// "none" (the uncontrolled car) or a path to a controller file.
ControllerSpec LoadControllerSpec(const std::string& name_or_path,
                                  ProvenanceRead provenance = ProvenanceRead::kKeep);
nlohmann::json ControllerSpecToJson(const ControllerSpec& spec);
// A fresh controller for one run (controllers keep state). "none" is the uncontrolled car; a type
// that is not registered is std::invalid_argument.
std::unique_ptr<Controller> MakeController(const ControllerSpec& spec);

// A controller type: how a file of its type is read, written and run. msmc and mac are registered
// by controller_io.cc itself; a new type registers itself with RegisterControllerType (or a
// ControllerTypeRegistration at namespace scope), with no edit to the loader. LoadControllerSpec
// reads `type` (one of ControllerTypeNames(), else the usual message listing them), `name`,
// `description` and `provenance`, then calls `read` with the file's top-level reader, then
// r.Finish(): every key `read` did not consume is an "unknown key" error, as for msmc and mac.
struct ControllerType {
  // Required: reads the type's own keys into `spec` (its settings, limits, ...), strictly (the
  // JsonObjectReader getters: InputError naming the file and the key).
  std::function<void(JsonObjectReader& r, ControllerSpec* spec)> read;
  // Required: a fresh controller for one run.
  std::function<std::unique_ptr<Controller>(const ControllerSpec& spec)> make;
  // Optional: the type's keys for ControllerSpecToJson (type, name, description and provenance
  // are written for it); default: spec.settings' keys.
  std::function<void(const ControllerSpec& spec, nlohmann::json* j)> write;
  // Optional: its numeric fields (NumericFields, the tuner's decision vector); default: none.
  std::function<std::vector<SpecField>(ControllerSpec* spec)> numeric_fields;
};
// Registers `type` under `name` (thread-safe). std::invalid_argument for an empty name, "none", a
// name already registered, or a missing read or make.
void RegisterControllerType(const std::string& name, ControllerType type);
// The registered type names, in registration order ("msmc", "mac", then the others).
std::vector<std::string> ControllerTypeNames();

// Registers a type when the program starts: `const ControllerTypeRegistration kMine("mine",
// {...});` at namespace scope. In a static library, a file that holds nothing the program calls is
// not linked, and its registration never runs: put it in a file the program uses, or call
// RegisterControllerType from main.
struct ControllerTypeRegistration {
  ControllerTypeRegistration(const std::string& name, ControllerType type) {
    RegisterControllerType(name, std::move(type));
  }
};

}  // namespace yawlab
