// Vehicle files (data/vehicles/*.json):
//
//   {"name": "paper_sedan", "description": "...",
//    "params": {"mass_kg": 1280.0, "sprung_mass_kg": 1160.0, ...}}
//
// `params` has one key per field of VehicleParams::Visit, by its name. Every field is required
// except steering_ratio, steering_delay_s, steering_lag_time_constant_s (0: no actuator dynamics)
// and the two numerical constants at the end of the list (min_speed_mps,
// accel_filter_time_constant_s), which default to the values in vehicle_params.h. Per-axle tire
// keys (front_/rear_cornering_stiffness_N_per_rad, front_/rear_longitudinal_stiffness_N) may be
// given by the old single key (cornering_stiffness_N_per_rad, longitudinal_stiffness_N) for both
// axles alike (kFieldShorthands), never both forms. `driven_axle` ("front", "rear" or "all",
// default "all") says which wheels a drive torque turns. Each value must
// lie in its FieldInfo range, and the set must be physically consistent (CheckVehiclePhysics).
// `description` is optional. Errors are InputErrors naming the file and the key path.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "model/io/errors.h"
#include "model/vehicle_params.h"

namespace yawlab {

struct NamedVehicle {
  std::string name;
  std::string description;
  VehicleParamsd params;
};

// Loads a vehicle file.
VehicleParamsd LoadVehicle(const std::string& path);
NamedVehicle LoadNamedVehicle(const std::string& path);

// Reads a vehicle object (the whole file's content, or one embedded at `key_prefix` of `file`).
VehicleParamsd ReadVehicle(const nlohmann::json& value, const std::string& file,
                           const std::string& key_prefix = "");
NamedVehicle ReadNamedVehicle(const nlohmann::json& value, const std::string& file,
                              const std::string& key_prefix = "");

// Throws InputError "FILE: key 'PREFIX.field': ..." unless every field lies in its FieldInfo range
// and the parameters are physically consistent:
//   sprung_mass_kg <= mass_kg;
//   roll_arm_m <= cg_height_m (the roll axis is not below the ground);
//   (sprung_mass_kg * roll_arm_m)^2 < mass_kg * roll_inertia_kgm2 (the 2x2 mass matrix of the
//   lateral and roll equations, [[m, m_s h_c], [m_s h_c, I_xx_s]], is positive definite).
// `key_prefix` is where the fields live in `file` ("params", or "plant_factors" for a scenario's
// plant), `what` what they describe in the message ("" or "the plant's").
void CheckVehicle(const VehicleParamsd& params, const std::string& file,
                  const std::string& key_prefix, const std::string& what = "");

// The vehicle file for `params`, fields in Visit order, two-space indented, ending in a newline.
// Numbers print in nlohmann's shortest round-trip form, so LoadVehicle reads back the same bits.
std::string VehicleToJson(const VehicleParamsd& params, const std::string& name,
                          const std::string& description);

}  // namespace yawlab
