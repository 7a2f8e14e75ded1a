#include "sim/io/scenario_io.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "model/io/csv.h"
#include "model/io/json_reader.h"
#include "model/io/vehicle_io.h"

namespace yawlab {
namespace {

namespace fs = std::filesystem;

constexpr double kMinMu = 0.05;
constexpr double kMaxMu = 1.5;
constexpr double kMaxSteerDeg = 720.0;
constexpr double kMaxTime_s = 600.0;

// `relative` resolved against the folder of `file`, normalised for messages.
std::string Resolve(const std::string& file, const std::string& relative) {
  const fs::path path(relative);
  if (path.is_absolute()) return path.lexically_normal().string();
  return (fs::path(file).parent_path() / path).lexically_normal().string();
}

// The path a key names, which must exist as a regular file.
std::string ReferencedFile(JsonObjectReader& reader, const std::string& key,
                           const std::string& relative, const char* what) {
  if (relative.empty())
    reader.Fail(key, std::string("expected the path of ") + what + ", got \"\"");
  const std::string resolved = Resolve(reader.file(), relative);
  std::error_code error;
  if (!fs::is_regular_file(resolved, error)) {
    reader.Fail(key,
                std::string(what) + " '" + relative + "' (resolved to '" + resolved +
                    "', relative to the folder of this file) " +
                    (fs::exists(resolved, error) ? "is not a regular file" : "does not exist"));
  }
  return resolved;
}

// Whether `value` is n * `step` for an integer n >= 1 (within 1e-9 relative).
bool IsMultiple(double value, double step) {
  const double n = std::round(value / step);
  return n >= 1.0 && std::abs(value - n * step) <= 1e-9 * value;
}

void ReadVehicleKey(JsonObjectReader& reader, Scenario& scenario) {
  const nlohmann::json& value = reader.Get("vehicle");
  if (value.is_object()) {
    scenario.vehicle = ReadVehicle(value, reader.file(), reader.KeyPath("vehicle"));
    return;
  }
  if (!value.is_string()) {
    reader.Fail("vehicle",
                "expected the path of a vehicle file (or a vehicle object), got " + value.dump());
  }
  const std::string resolved =
      ReferencedFile(reader, "vehicle", value.get<std::string>(), "vehicle file");
  try {
    scenario.vehicle = LoadVehicle(resolved);
  } catch (const InputError& e) {
    // The message names the vehicle file; say which scenario brought it in.
    throw InputError(std::string(e.what()) + " (vehicle of scenario " + reader.file() + ")");
  }
}

void ReadPlantFactors(JsonObjectReader& reader, Scenario& scenario) {
  if (!reader.Has("plant_factors")) return;
  JsonObjectReader factors = reader.Object("plant_factors");
  std::vector<std::string> fields;
  scenario.vehicle.Visit(
      [&](const char* name, const double&, const FieldInfo&) { fields.emplace_back(name); });
  for (const std::string& key : factors.Keys()) {
    bool known = false;
    for (const std::string& field : fields) known = known || field == key;
    const FieldShorthand* shorthand = nullptr;
    for (const FieldShorthand& s : kFieldShorthands) {
      if (key == s.name) shorthand = &s;
    }
    if (shorthand != nullptr) {  // the old single key: the same factor on both axles
      for (const char* axle : {shorthand->front, shorthand->rear}) {
        if (factors.Has(axle)) {
          factors.Fail(key, std::string("gives both axles, and '") + axle +
                                "' gives one: use either the single key or " + shorthand->front +
                                " and " + shorthand->rear);
        }
      }
      const double factor = factors.Number(key, 0.1, 10.0);
      scenario.plant_factors[shorthand->front] = factor;
      scenario.plant_factors[shorthand->rear] = factor;
      continue;
    }
    if (!known) {
      const std::string nearest = NearestName(key, fields);
      throw InputError(reader.file() + ": unknown key '" + factors.KeyPath(key) +
                       "': not a vehicle field" +
                       (nearest.empty() ? " (plant factors are keyed by vehicle field names)"
                                        : " (did you mean '" + nearest + "'?)"));
    }
    scenario.plant_factors[key] = factors.Number(key, 0.1, 10.0);
  }
  factors.Finish();
  CheckVehicle(scenario.Plant(), reader.file(), factors.key_prefix(), "the plant's");
}

FrictionMap ReadFriction(JsonObjectReader reader) {
  FrictionMap map;
  const std::string type = reader.String("type", {"uniform", "time_step", "zones"});
  if (type == "uniform") {
    map.kind = FrictionMap::Kind::kUniform;
    map.mu = reader.Number("friction_coefficient", kMinMu, kMaxMu);
  } else if (type == "time_step") {
    map.kind = FrictionMap::Kind::kTimeStep;
    map.mu = reader.Number("friction_coefficient", kMinMu, kMaxMu);
    map.mu_after = reader.Number("friction_after", kMinMu, kMaxMu);
    map.switch_time_s = reader.Number("switch_time_s", 0.0, kMaxTime_s, "s");
  } else {
    map.kind = FrictionMap::Kind::kZones;
    std::vector<JsonObjectReader> zones = reader.ObjectArray("zones", 1);
    for (size_t i = 0; i < zones.size(); ++i) {
      FrictionZone zone;
      zone.start_x_m = zones[i].Number("start_x_m", -1e6, 1e6, "m");
      zone.mu = zones[i].Number("friction_coefficient", kMinMu, kMaxMu);
      if (i > 0 && !(zone.start_x_m > map.zones.back().start_x_m)) {
        zones[i].Fail("start_x_m", FormatNumberForMessage(zone.start_x_m) +
                                       " m does not exceed the previous zone's start_x_m = " +
                                       FormatNumberForMessage(map.zones.back().start_x_m) +
                                       " m (zones must be in strictly increasing start_x_m)");
      }
      zones[i].Finish();
      map.zones.push_back(zone);
    }
    map.mu = map.zones.front().mu;
  }
  map.right_factor = reader.NumberOr("right_side_factor", 1.0, 0.05, 20.0);
  reader.Finish();
  return map;
}

SteeringProfile ReadSteering(JsonObjectReader reader) {
  using Kind = SteeringProfile::Kind;
  SteeringProfile s;
  const std::string type = reader.String(
      "type", {"ramp", "step", "sine", "paper_dlc", "sine_with_dwell", "increasing", "table"});
  auto start = [&] { s.start_s = reader.Number("start_s", 0.0, kMaxTime_s, "s"); };
  auto amplitude = [&] {
    s.amplitude_deg = reader.Number("amplitude_sw_deg", -kMaxSteerDeg, kMaxSteerDeg, "deg");
  };
  if (type == "ramp") {
    s.kind = Kind::kRamp;
    start();
    s.end_s = reader.Number("end_s", 0.0, kMaxTime_s, "s");
    if (!(s.end_s > s.start_s)) {
      reader.Fail("end_s", "expected a time after start_s = " + FormatNumberForMessage(s.start_s) +
                               " s, got " + FormatNumberForMessage(s.end_s));
    }
    amplitude();
  } else if (type == "step") {
    s.kind = Kind::kStep;
    start();
    amplitude();
    s.rate_deg_per_s = reader.NumberOr("rate_deg_per_s", 0.0, 0.0, 1e5, "deg/s");
  } else if (type == "sine") {
    s.kind = Kind::kSine;
    start();
    amplitude();
    s.period_s = reader.Number("period_s", 1e-3, kMaxTime_s, "s");
    s.cycles = reader.NumberOr("cycles", 1.0, 0.01, 1000.0);
  } else if (type == "paper_dlc") {
    s.kind = Kind::kPaperDlc;
    start();
    amplitude();
    s.period_s = reader.Number("period_s", 1e-3, kMaxTime_s, "s");
    s.pause_s = reader.Number("pause_s", 0.0, kMaxTime_s, "s");
  } else if (type == "sine_with_dwell") {
    s.kind = Kind::kSineWithDwell;
    start();
    amplitude();
    s.frequency_hz = reader.NumberOr("frequency_hz", 0.7, 0.01, 100.0, "Hz");
    s.dwell_s = reader.NumberOr("dwell_s", 0.5, 0.0, kMaxTime_s, "s");
  } else if (type == "increasing") {
    s.kind = Kind::kIncreasing;
    start();
    s.rate_deg_per_s = reader.Number("rate_deg_per_s", -1e4, 1e4, "deg/s");
    if (s.rate_deg_per_s == 0.0) {
      reader.Fail("rate_deg_per_s", "expected a non-zero rate (0 never steers), got 0");
    }
    s.amplitude_deg = reader.NumberOr("amplitude_sw_deg", 0.0, -kMaxSteerDeg, kMaxSteerDeg, "deg");
  } else {
    s.kind = Kind::kTable;
    const std::string resolved =
        ReferencedFile(reader, "csv", reader.String("csv"), "steering table");
    try {
      const CsvTable table = ReadCsv(resolved, "t_s");
      s.table_time_s = table.Column("t_s");
      s.table_steer_deg = table.Column("steer_sw_deg");
      for (size_t i = 0; i < s.table_steer_deg.size(); ++i) {
        if (std::abs(s.table_steer_deg[i]) > kMaxSteerDeg) {
          throw InputError(resolved + ":" + std::to_string(CsvTable::LineOfRow(i)) +
                           ": column 'steer_sw_deg': expected a number in [-720, 720] deg, got " +
                           FormatNumberForMessage(s.table_steer_deg[i]));
        }
      }
    } catch (const InputError& e) {
      // The message names the CSV file; say which scenario brought it in.
      throw InputError(std::string(e.what()) + " (steering table of scenario " + reader.file() +
                       ")");
    }
  }
  reader.Finish();
  return s;
}

// Reads an optional step that must be an integer multiple of dt_s.
double StepMultiple(JsonObjectReader& reader, const std::string& key, double default_value,
                    double dt_s) {
  const bool given = reader.Has(key);
  const double value = reader.NumberOr(key, default_value, 1e-5, 10.0, "s");
  if (!IsMultiple(value, dt_s)) {
    reader.Fail(key, (given ? "" : "the default ") + FormatNumberForMessage(value) +
                         " s is not an integer multiple of dt_s = " + FormatNumberForMessage(dt_s) +
                         " s" + (given ? "" : "; set " + key));
  }
  return value;
}

}  // namespace

Scenario ReadScenario(const nlohmann::json& value, const std::string& file) {
  JsonObjectReader reader(value, file);
  Scenario scenario;
  scenario.source_file = file;
  scenario.name = reader.String("name");
  if (scenario.name.empty()) reader.Fail("name", "expected a non-empty name, got \"\"");
  scenario.description = reader.StringOr("description", "");
  ReadVehicleKey(reader, scenario);
  ReadPlantFactors(reader, scenario);

  scenario.initial_speed_mps = reader.Number("initial_speed_mps", 0.5, 80.0, "m/s");
  if (scenario.initial_speed_mps <= 0.5) {
    reader.Fail("initial_speed_mps", "expected a number in (0.5, 80] m/s, got 0.5");
  }
  scenario.friction = ReadFriction(reader.Object("friction"));
  scenario.steering = ReadSteering(reader.Object("steering"));
  scenario.duration_s = reader.Number("duration_s", 0.01, kMaxTime_s, "s");
  scenario.dt_s = reader.NumberOr("dt_s", 0.001, 1e-5, 0.01, "s");
  scenario.controller_dt_s = StepMultiple(reader, "controller_dt_s", scenario.dt_s, scenario.dt_s);
  scenario.log_dt_s = StepMultiple(reader, "log_dt_s", 0.01, scenario.dt_s);
  const bool score_given = reader.Has("score_from_s");
  scenario.score_from_s = reader.NumberOr("score_from_s", 1.0, 0.0, kMaxTime_s, "s");
  if (scenario.score_from_s >= scenario.duration_s) {
    reader.Fail("score_from_s", "expected a time before duration_s = " +
                                    FormatNumberForMessage(scenario.duration_s) + " s, got " +
                                    (score_given ? "" : "the default ") +
                                    FormatNumberForMessage(scenario.score_from_s) +
                                    (score_given ? "" : "; set score_from_s"));
  }
  scenario.spin_beta_deg = reader.NumberOr("spin_beta_deg", 15.0, 0.1, 90.0, "deg");
  scenario.terminate_beta_deg =
      reader.NumberOr("terminate_beta_deg", 90.0, scenario.spin_beta_deg, 180.0, "deg");
  scenario.drive_torque_Nm = reader.NumberOr("drive_torque_Nm", 0.0, -5000.0, 5000.0, "N*m");
  if (reader.Has("sensors")) {
    JsonObjectReader sensors = reader.Object("sensors");
    SensorModel& m = scenario.sensors;
    m.VisitFields([&](const char* name, double& field, double lo, double hi, const char* unit) {
      field = sensors.NumberOr(name, 0.0, lo, hi, unit);
    });
    m.seed = static_cast<unsigned>(sensors.IntegerOr("seed", 1, 0, 2147483647));
    sensors.Finish();
  }
  reader.Finish();
  return scenario;
}

namespace {

nlohmann::json FrictionToJson(const FrictionMap& f) {
  nlohmann::json j = nlohmann::json::object();
  j["type"] = FrictionMap::KindName(f.kind);
  if (f.kind == FrictionMap::Kind::kZones) {
    nlohmann::json zones = nlohmann::json::array();
    for (const FrictionZone& z : f.zones) {
      zones.push_back({{"start_x_m", z.start_x_m}, {"friction_coefficient", z.mu}});
    }
    j["zones"] = zones;
  } else {
    j["friction_coefficient"] = f.mu;
  }
  if (f.kind == FrictionMap::Kind::kTimeStep) {
    j["friction_after"] = f.mu_after;
    j["switch_time_s"] = f.switch_time_s;
  }
  j["right_side_factor"] = f.right_factor;
  return j;
}

nlohmann::json SteeringToJson(const SteeringProfile& s, const std::string& table_csv) {
  using Kind = SteeringProfile::Kind;
  nlohmann::json j = nlohmann::json::object();
  j["type"] = SteeringProfile::KindName(s.kind);
  if (s.kind == Kind::kTable) {
    j["csv"] = table_csv;
    return j;
  }
  j["start_s"] = s.start_s;
  j["amplitude_sw_deg"] = s.amplitude_deg;
  switch (s.kind) {
    case Kind::kRamp:
      j["end_s"] = s.end_s;
      break;
    case Kind::kStep:
    case Kind::kIncreasing:
      j["rate_deg_per_s"] = s.rate_deg_per_s;
      break;
    case Kind::kSine:
      j["period_s"] = s.period_s;
      j["cycles"] = s.cycles;
      break;
    case Kind::kPaperDlc:
      j["period_s"] = s.period_s;
      j["pause_s"] = s.pause_s;
      break;
    case Kind::kSineWithDwell:
      j["frequency_hz"] = s.frequency_hz;
      j["dwell_s"] = s.dwell_s;
      break;
    case Kind::kTable:
      break;
  }
  return j;
}

}  // namespace

nlohmann::json ScenarioToJson(const Scenario& scenario, const std::string& table_csv) {
  nlohmann::json j = nlohmann::json::object();
  j["name"] = scenario.name;
  j["description"] = scenario.description;
  j["vehicle"] = ParseJsonText(VehicleToJson(scenario.vehicle, "vehicle_of_" + scenario.name, ""),
                               scenario.name + " (vehicle)");
  nlohmann::json factors = nlohmann::json::object();
  for (const auto& [field, factor] : scenario.plant_factors) factors[field] = factor;
  j["plant_factors"] = factors;
  j["initial_speed_mps"] = scenario.initial_speed_mps;
  j["friction"] = FrictionToJson(scenario.friction);
  j["steering"] = SteeringToJson(scenario.steering, table_csv);
  j["duration_s"] = scenario.duration_s;
  j["dt_s"] = scenario.dt_s;
  j["controller_dt_s"] = scenario.controller_dt_s;
  j["log_dt_s"] = scenario.log_dt_s;
  j["score_from_s"] = scenario.score_from_s;
  j["spin_beta_deg"] = scenario.spin_beta_deg;
  j["terminate_beta_deg"] = scenario.terminate_beta_deg;
  j["drive_torque_Nm"] = scenario.drive_torque_Nm;
  if (scenario.sensors.Active()) {
    SensorModel m = scenario.sensors;
    nlohmann::json sensors = nlohmann::json::object();
    m.VisitFields([&](const char* name, double& value, double, double, const char*) {
      sensors[name] = value;
    });
    sensors["seed"] = m.seed;
    j["sensors"] = sensors;
  }
  return j;
}

std::string SteeringTableCsv(const SteeringProfile& steering) {
  std::string csv = "t_s,steer_sw_deg\n";
  for (size_t i = 0; i < steering.table_time_s.size(); ++i) {
    csv += fmt::format("{:.17g},{:.17g}\n", steering.table_time_s[i], steering.table_steer_deg[i]);
  }
  return csv;
}

Scenario LoadScenario(const std::string& path) { return ReadScenario(ParseJsonFile(path), path); }

Scenario WithVehicle(const Scenario& scenario, const VehicleParamsd& vehicle,
                     const std::string& vehicle_file) {
  Scenario s = scenario;
  s.vehicle = vehicle;
  CheckVehicle(s.Plant(), vehicle_file, "params",
               "the plant's (on scenario " + scenario.name + ", its plant_factors applied)");
  return s;
}

}  // namespace yawlab
