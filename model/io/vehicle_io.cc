#include "model/io/vehicle_io.h"

#include <cmath>
#include <cstring>

#include "model/io/json_reader.h"

namespace yawlab {
namespace {

// The numerical constants at the end of the field list, which a vehicle file may leave out.
bool HasDefault(const char* field) {
  return std::strcmp(field, "steering_ratio") == 0 || std::strcmp(field, "min_speed_mps") == 0 ||
         std::strcmp(field, "accel_filter_time_constant_s") == 0 ||
         std::strcmp(field, "steering_delay_s") == 0 ||
         std::strcmp(field, "steering_lag_time_constant_s") == 0;
}

// The shorthand (kFieldShorthands) whose front or rear field is `field`, or nullptr.
const FieldShorthand* ShorthandOf(const char* field) {
  for (const FieldShorthand& s : kFieldShorthands) {
    if (std::strcmp(field, s.front) == 0 || std::strcmp(field, s.rear) == 0) return &s;
  }
  return nullptr;
}

std::string WithUnit(double value, const char* unit) {
  const std::string number = FormatNumberForMessage(value);
  return std::strcmp(unit, "1") == 0 ? number : number + " " + unit;
}

}  // namespace

NamedVehicle ReadNamedVehicle(const nlohmann::json& value, const std::string& file,
                              const std::string& key_prefix) {
  JsonObjectReader reader(value, file, key_prefix);
  NamedVehicle vehicle;
  vehicle.name = reader.String("name");
  if (vehicle.name.empty()) reader.Fail("name", "expected a non-empty name, got \"\"");
  vehicle.description = reader.StringOr("description", "");
  JsonObjectReader params = reader.Object("params");
  const VehicleParamsd defaults;
  // An old single key stands for both axles; with either axle key as well it is ambiguous.
  for (const FieldShorthand& s : kFieldShorthands) {
    if (!params.Has(s.name)) continue;
    for (const char* axle : {s.front, s.rear}) {
      if (params.Has(axle)) {
        params.Fail(s.name, std::string("gives both axles, and '") + axle +
                                "' gives one: use either the single key (both axles alike) or " +
                                s.front + " and " + s.rear);
      }
    }
  }
  vehicle.params.Visit([&](const char* name, double& field, const FieldInfo& info) {
    const FieldShorthand* shorthand = ShorthandOf(name);
    if (shorthand != nullptr && params.Has(shorthand->name)) {
      field = params.Number(shorthand->name, info.min, info.max, info.unit);
    } else if (HasDefault(name)) {
      double default_value = 0.0;
      defaults.Visit([&](const char* other, const double& x, const FieldInfo&) {
        if (std::strcmp(other, name) == 0) default_value = x;
      });
      field = params.NumberOr(name, default_value, info.min, info.max, info.unit);
    } else {
      field = params.Number(name, info.min, info.max, info.unit);
    }
  });
  if (params.Has("driven_axle")) {
    const std::string axle = params.String("driven_axle", {"front", "rear", "all"});
    vehicle.params.driven_axle = axle == "front"  ? DrivenAxle::kFront
                                 : axle == "rear" ? DrivenAxle::kRear
                                                  : DrivenAxle::kAll;
  }
  params.Finish();
  reader.Finish();
  CheckVehicle(vehicle.params, file, params.key_prefix());
  return vehicle;
}

VehicleParamsd ReadVehicle(const nlohmann::json& value, const std::string& file,
                           const std::string& key_prefix) {
  return ReadNamedVehicle(value, file, key_prefix).params;
}

NamedVehicle LoadNamedVehicle(const std::string& path) {
  return ReadNamedVehicle(ParseJsonFile(path), path);
}

VehicleParamsd LoadVehicle(const std::string& path) { return LoadNamedVehicle(path).params; }

void CheckVehicle(const VehicleParamsd& p, const std::string& file, const std::string& key_prefix,
                  const std::string& what) {
  const std::string prefix = key_prefix.empty() ? "" : key_prefix + ".";
  const std::string owner = what.empty() ? "" : what + " ";
  auto fail = [&](const std::string& field, const std::string& message) {
    throw InputError(file + ": key '" + prefix + field + "': " + message);
  };
  p.Visit([&](const char* name, const double& value, const FieldInfo& info) {
    if (!std::isfinite(value) || value < info.min || value > info.max) {
      fail(name, owner + name + " = " + WithUnit(value, info.unit) + " is outside [" +
                     FormatNumberForMessage(info.min) + ", " + FormatNumberForMessage(info.max) +
                     "] (" + info.doc + ")");
    }
  });
  if (p.sprung_mass_kg > p.mass_kg) {
    fail("sprung_mass_kg", owner + "sprung_mass_kg = " + WithUnit(p.sprung_mass_kg, "kg") +
                               " exceeds mass_kg = " + WithUnit(p.mass_kg, "kg") +
                               " (the sprung mass is part of the total mass)");
  }
  if (p.roll_arm_m > p.cg_height_m) {
    fail("roll_arm_m", owner + "roll_arm_m = " + WithUnit(p.roll_arm_m, "m") +
                           " exceeds cg_height_m = " + WithUnit(p.cg_height_m, "m") +
                           " (the roll axis would lie below the ground)");
  }
  const double coupling = p.sprung_mass_kg * p.roll_arm_m;
  const double product = p.mass_kg * p.roll_inertia_kgm2;
  if (!(coupling * coupling < product)) {
    fail("roll_inertia_kgm2",
         owner + "lateral/roll mass matrix is not positive definite: (sprung_mass_kg * " +
             "roll_arm_m)^2 = " + WithUnit(coupling * coupling, "kg^2*m^2") +
             " must be less than mass_kg * roll_inertia_kgm2 = " + WithUnit(product, "kg^2*m^2") +
             " (raise roll_inertia_kgm2 or lower roll_arm_m)");
  }
}

std::string VehicleToJson(const VehicleParamsd& params, const std::string& name,
                          const std::string& description) {
  nlohmann::ordered_json out;
  out["name"] = name;
  out["description"] = description;
  nlohmann::ordered_json fields = nlohmann::ordered_json::object();
  params.Visit(
      [&](const char* field, const double& value, const FieldInfo&) { fields[field] = value; });
  fields["driven_axle"] = DrivenAxleName(params.driven_axle);
  out["params"] = std::move(fields);
  return out.dump(2) + "\n";
}

}  // namespace yawlab
