// JSON Schemas of the input file kinds (docs/schemas/*.schema.json), generated from the field
// lists the loaders use: VehicleParams::Visit (names, ranges, units), kFieldShorthands,
// NumericFields of each controller type, SensorModel::VisitFields. The structure the loaders
// spell out in code (scenario friction and steering, uncertainty sets, design specs) is written
// here once and checked against the loaders key by key.
//
// The tests: the committed schemas are what this file generates (YAWLAB_WRITE_SCHEMAS=DIR writes
// them to DIR instead); a vehicle field is required in the schema exactly when the loader
// requires it; every numeric bound of a scenario schema is the loader's (the bound loads, the next
// double beyond it does not); every shipped data file validates against its schema
// (tests/docs/validate_schemas.py, a separate ctest).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "control/io/controller_io.h"
#include "model/io/errors.h"
#include "model/io/vehicle_io.h"
#include "model/vehicle_params.h"
#include "sim/io/scenario_io.h"
#include "sim/scenario.h"
#include "tests/run_yawlab.h"

namespace yawlab {
namespace {

using Json = nlohmann::ordered_json;

const std::string kDataDir = YAWLAB_DATA_DIR;
const std::string kSchemaDir = std::string(YAWLAB_TEST_DIR) + "/../docs/schemas";
const char* const kDraft = "https://json-schema.org/draft/2020-12/schema";

Json Number(double min, double max, const std::string& unit, const std::string& doc = "") {
  Json j = {{"type", "number"}, {"minimum", min}, {"maximum", max}};
  std::string text = doc;
  if (!unit.empty() && unit != "1") text += (text.empty() ? "" : ", ") + std::string("in ") + unit;
  if (!text.empty()) j["description"] = text;
  return j;
}
// A value of one JSON type ("string", "boolean"), with an optional description.
Json Typed(const char* type, const std::string& doc = "") {
  Json j = {{"type", type}};
  if (!doc.empty()) j["description"] = doc;
  return j;
}
Json String(const std::string& doc = "") { return Typed("string", doc); }
Json Boolean(const std::string& doc = "") { return Typed("boolean", doc); }
Json Enum(const std::vector<std::string>& values, const std::string& doc = "") {
  Json j = {{"enum", values}};
  if (!doc.empty()) j["description"] = doc;
  return j;
}
Json Object(const Json& properties, const std::vector<std::string>& required = {}) {
  Json j = {{"type", "object"}, {"properties", properties}};
  if (!required.empty()) j["required"] = required;
  j["additionalProperties"] = false;
  return j;
}
Json Integer(long long min, long long max) {
  return {{"type", "integer"}, {"minimum", min}, {"maximum", max}};
}
Json ArrayOf(const Json& items, int min_items = 0) {
  Json j = {{"type", "array"}, {"items", items}};
  if (min_items > 0) j["minItems"] = min_items;
  return j;
}
Json Document(const std::string& id, const std::string& title, Json body) {
  Json j = {{"$schema", kDraft},
            {"$id", "https://yawlab.invalid/schemas/" + id + ".schema.json"},
            {"title", title}};
  for (auto it = body.begin(); it != body.end(); ++it) j[it.key()] = it.value();
  return j;
}

std::vector<std::string> VehicleFieldNames() {
  std::vector<std::string> names;
  VehicleParamsd().Visit(
      [&](const char* name, const double&, const FieldInfo&) { names.push_back(name); });
  return names;
}

// The loader's answer: does paper_sedan.json load without `field`?
bool VehicleLoadsWithout(const std::string& field) {
  std::ifstream in(kDataDir + "/vehicles/paper_sedan.json");
  nlohmann::json doc = nlohmann::json::parse(in);
  doc["params"].erase(field);
  try {
    ReadVehicle(doc, "paper_sedan.json");
    return true;
  } catch (const InputError&) {
    return false;
  }
}

bool IsShorthandAxleKey(const std::string& field) {
  for (const FieldShorthand& s : kFieldShorthands) {
    if (field == s.front || field == s.rear) return true;
  }
  return false;
}

// The vehicle object: a vehicle file, or a scenario's embedded vehicle.
Json VehicleObject() {
  Json params = Json::object();
  std::vector<std::string> required;
  VehicleParamsd().Visit([&](const char* name, const double&, const FieldInfo& info) {
    params[name] = Number(info.min, info.max, info.unit, info.doc);
    if (!IsShorthandAxleKey(name) && !VehicleLoadsWithout(name)) required.push_back(name);
  });
  for (const FieldShorthand& s : kFieldShorthands) {
    Json front = params[s.front];
    front["description"] = std::string("both axles' ") + s.front + " and " + s.rear;
    params[s.name] = front;
  }
  params["driven_axle"] =
      Enum({"front", "rear", "all"}, "which wheels a drive torque turns (default all)");
  Json p = Object(params, required);
  Json all_of = Json::array();
  for (const FieldShorthand& s : kFieldShorthands) {
    // Either both axle keys and not the shorthand, or the shorthand and neither axle key.
    const auto needs = [](const std::vector<std::string>& keys) {
      Json j = Json::object();
      j["required"] = keys;
      return j;
    };
    Json axles = needs({s.front, s.rear});
    axles["not"] = needs({s.name});
    Json shorthand = needs({s.name});
    Json either_axle = Json::object();
    either_axle["anyOf"] = Json::array({needs({s.front}), needs({s.rear})});
    shorthand["not"] = either_axle;
    Json one = Json::object();
    one["oneOf"] = Json::array({axles, shorthand});
    all_of.push_back(one);
  }
  p["allOf"] = all_of;
  return Object({{"name", String()}, {"description", String()}, {"params", p}}, {"name", "params"});
}

Json VehicleSchema() {
  return Document("vehicle", "yawlab vehicle file (docs/file-formats.md)", VehicleObject());
}

Json PlantFactors() {
  std::vector<std::string> names = VehicleFieldNames();
  for (const FieldShorthand& s : kFieldShorthands) names.push_back(s.name);
  return {{"type", "object"},
          {"propertyNames", {{"enum", names}}},
          {"additionalProperties", Number(0.1, 10, "", "factor on the nominal vehicle's field")}};
}

Json FrictionSchema() {
  const Json mu = Number(0.05, 1.5, "");
  const Json side = Number(0.05, 20, "", "split-mu: the right wheels see this times mu");
  const Json uniform = Object(
      {{"type", {{"const", "uniform"}}}, {"friction_coefficient", mu}, {"right_side_factor", side}},
      {"type", "friction_coefficient"});
  const Json time_step =
      Object({{"type", {{"const", "time_step"}}},
              {"friction_coefficient", mu},
              {"friction_after", mu},
              {"switch_time_s", Number(0, 600, "s")},
              {"right_side_factor", side}},
             {"type", "friction_coefficient", "friction_after", "switch_time_s"});
  const Json zone = Object(
      {{"start_x_m", Number(-1e6, 1e6, "m", "strictly increasing")}, {"friction_coefficient", mu}},
      {"start_x_m", "friction_coefficient"});
  const Json zones = Object(
      {{"type", {{"const", "zones"}}}, {"zones", ArrayOf(zone, 1)}, {"right_side_factor", side}},
      {"type", "zones"});
  return {{"oneOf", {uniform, time_step, zones}}};
}

Json SteeringSchema() {
  const Json start = Number(0, 600, "s");
  const Json amplitude = Number(-720, 720, "deg", "steering-wheel angle, positive right");
  const auto kind = [](const char* type) { return Json{{"const", type}}; };
  Json kinds = Json::array();
  kinds.push_back(Object({{"type", kind("ramp")},
                          {"start_s", start},
                          {"end_s", Number(0, 600, "s", "after start_s")},
                          {"amplitude_sw_deg", amplitude}},
                         {"type", "start_s", "end_s", "amplitude_sw_deg"}));
  kinds.push_back(Object({{"type", kind("step")},
                          {"start_s", start},
                          {"amplitude_sw_deg", amplitude},
                          {"rate_deg_per_s", Number(0, 1e5, "deg/s", "0 = instantaneous")}},
                         {"type", "start_s", "amplitude_sw_deg"}));
  kinds.push_back(Object({{"type", kind("sine")},
                          {"start_s", start},
                          {"amplitude_sw_deg", amplitude},
                          {"period_s", Number(1e-3, 600, "s")},
                          {"cycles", Number(0.01, 1000, "", "default 1")}},
                         {"type", "start_s", "amplitude_sw_deg", "period_s"}));
  kinds.push_back(Object({{"type", kind("paper_dlc")},
                          {"start_s", start},
                          {"amplitude_sw_deg", amplitude},
                          {"period_s", Number(1e-3, 600, "s")},
                          {"pause_s", Number(0, 600, "s")}},
                         {"type", "start_s", "amplitude_sw_deg", "period_s", "pause_s"}));
  kinds.push_back(Object({{"type", kind("sine_with_dwell")},
                          {"start_s", start},
                          {"amplitude_sw_deg", amplitude},
                          {"frequency_hz", Number(0.01, 100, "Hz", "default 0.7")},
                          {"dwell_s", Number(0, 600, "s", "default 0.5")}},
                         {"type", "start_s", "amplitude_sw_deg"}));
  kinds.push_back(Object({{"type", kind("increasing")},
                          {"start_s", start},
                          {"rate_deg_per_s", Number(-1e4, 1e4, "deg/s", "non-zero")},
                          {"amplitude_sw_deg", Number(-720, 720, "deg", "cap, 0 = none")}},
                         {"type", "start_s", "rate_deg_per_s"}));
  kinds.push_back(Object(
      {{"type", kind("table")}, {"csv", String("CSV with t_s, steer_sw_deg, relative path")}},
      {"type", "csv"}));
  return {{"oneOf", kinds}};
}

Json SensorsSchema() {
  Json properties = Json::object();
  SensorModel().VisitFields([&](const char* name, double&, double lo, double hi, const char* unit) {
    properties[name] = Number(lo, hi, unit);
  });
  properties["seed"] = Integer(0, 2147483647);
  return Object(properties);
}

Json ScenarioSchema() {
  Json vehicle = {{"oneOf", {String("vehicle file, relative to the scenario"), VehicleObject()}}};
  Json initial_speed = {
      {"type", "number"}, {"exclusiveMinimum", 0.5}, {"maximum", 80}, {"description", "in m/s"}};
  Json properties = {
      {"name", String()},
      {"description", String()},
      {"vehicle", vehicle},
      {"plant_factors", PlantFactors()},
      {"initial_speed_mps", initial_speed},
      {"friction", FrictionSchema()},
      {"steering", SteeringSchema()},
      {"duration_s", Number(0.01, 600, "s")},
      {"dt_s", Number(1e-5, 0.01, "s", "default 0.001")},
      {"controller_dt_s", Number(1e-5, 10, "s", "a multiple of dt_s")},
      {"log_dt_s", Number(1e-5, 10, "s", "a multiple of dt_s, default 0.01")},
      {"score_from_s", Number(0, 600, "s", "before duration_s, default 1")},
      {"spin_beta_deg", Number(0.1, 90, "deg", "default 15")},
      {"terminate_beta_deg", Number(0.1, 180, "deg", "at least spin_beta_deg, default 90")},
      {"drive_torque_Nm", Number(-5000, 5000, "N*m", "per driven wheel")},
      {"sensors", SensorsSchema()}};
  return Document("scenario", "yawlab scenario file (docs/file-formats.md)",
                  Object(properties, {"name", "vehicle", "initial_speed_mps", "friction",
                                      "steering", "duration_s"}));
}

// A controller type's closed object: its numeric fields from NumericFields, by section.
Json ControllerTypeSchema(const std::string& type) {
  ControllerSpec spec;
  spec.type = type;
  Json properties = {
      {"type", {{"const", type}}},
      {"name", String()},
      {"description", String()},
      {"friction_belief",
       {{"oneOf", {Enum({"estimated", "true"}), Number(0.05, 1.5, "", "a fixed mu")}}}},
      {"provenance", {{"type", "object"}}}};
  Json sections = Json::object();
  for (const SpecField& f : NumericFields(&spec)) {
    const std::string path = f.path;
    const size_t dot = path.find('.');
    if (dot == std::string::npos) {
      properties[path] = Number(f.min, f.max, f.unit);
    } else {
      sections[path.substr(0, dot)][path.substr(dot + 1)] = Number(f.min, f.max, f.unit);
    }
  }
  sections["phase_plane"]["boundary"] = Enum({"vehicle", "fixed"});
  sections["phase_plane"]["rho_fixed"] = {{"enum", {nullptr, 0, 1}}};
  sections["observer"]["beta_source"] = Enum({"observer", "truth"});
  sections["observer"]["saturation_weighting"] = Boolean();
  sections["actuators"]["afs_max_deg"] = Number(0, 45, "deg");
  sections["actuators"]["afs_rate_max_deg_per_s"] = Number(0.1, 10000, "deg/s");
  if (type == "msmc") {
    sections["upper_layer"]["sideslip_channel"] = Enum({"yaw_rate", "lateral_force"});
    properties["coordination"] = Enum({"paper", "bounded_beta", "full"});
    properties["gain_placement"] = Enum({"inside", "outside"});
    properties["reference_roll_steer"] = Boolean();
    properties["reference_dynamics"] = Enum({"first_order", "bicycle"});
  } else {
    properties["allocation_mode"] = Enum({"weighted", "paper", "full"});
  }
  for (auto it = sections.begin(); it != sections.end(); ++it) {
    properties[it.key()] = Object(it.value());
  }
  return Object(properties, {"type"});
}

Json ControllerSchema() {
  return Document("controller", "yawlab controller file, types msmc and mac (docs/file-formats.md)",
                  {{"oneOf", {ControllerTypeSchema("msmc"), ControllerTypeSchema("mac")}}});
}

Json UncertaintySchema() {
  Json corner = Object(
      {{"name", String()},
       {"plant_factors",
        {{"oneOf",
          {PlantFactors(),
           {{"const", "scenario"}, {"description", "keep each scenario's own plant factors"}}}}}},
       {"friction_offset", Number(-1, 1, "", "added to every mu")}},
      {"name"});
  Json keys = ArrayOf(
      {{"type", "string"},
       {"pattern",
        "^(vehicle\\.|plant_factors\\.|sensors\\.)[a-z_0-9A-Z]+$|^road\\.friction_(offset|factor)$|"
        "^initial_speed_(mps|factor)$"}},
      1);
  const auto dist = [&](const char* type, Json extra, std::vector<std::string> required) {
    Json p = {{"name", String()}, {"keys", keys}, {"type", {{"const", type}}}};
    for (auto it = extra.begin(); it != extra.end(); ++it) p[it.key()] = it.value();
    required.insert(required.begin(), {"name", "keys", "type"});
    return Object(p, required);
  };
  const Json number = {{"type", "number"}};
  Json distribution = {
      {"oneOf",
       {dist("uniform", {{"min", number}, {"max", number}}, {"min", "max"}),
        dist("normal",
             {{"mean", number},
              {"sigma", {{"type", "number"}, {"minimum", 0}}},
              {"min", number},
              {"max", number}},
             {"mean", "sigma", "min", "max"}),
        dist("discrete",
             {{"values", ArrayOf(number, 1)},
              {"probabilities", ArrayOf({{"type", "number"}, {"minimum", 0}, {"maximum", 1}}, 1)}},
             {"values", "probabilities"})}}};
  Json body = Object({{"name", String()},
                      {"description", String()},
                      {"corners", ArrayOf(corner, 1)},
                      {"distributions", ArrayOf(distribution, 1)}},
                     {"name"});
  body["anyOf"] = {{{"required", {"corners"}}}, {{"required", {"distributions"}}}};
  return Document("uncertainty", "yawlab uncertainty set (docs/file-formats.md)", body);
}

Json DesignSpecSchema() {
  std::vector<std::string> paths;
  for (const char* type : {"msmc", "mac"}) {
    ControllerSpec spec;
    spec.type = type;
    for (const SpecField& f : NumericFields(&spec)) {
      if (std::find(paths.begin(), paths.end(), f.path) == paths.end()) paths.push_back(f.path);
    }
  }
  Json variable = Object({{"path", Enum(paths, "a numeric key of the start controller's type")},
                          {"min", Number(-1e9, 1e9, "")},
                          {"max", Number(-1e9, 1e9, "")},
                          {"log_scale", Boolean()}},
                         {"path", "min", "max"});
  Json standard_tests = Object(
      {{"base_scenario", String("scenario file")},
       {"fmvss126", Object({{"max_amplitude_deg", Number(1, 300, "deg")}})},
       {"iso3888", ArrayOf(Object({{"part", {{"enum", {1, 2}}}}, {"mu", Number(0.05, 1.5, "")}},
                                  {"part", "mu"}),
                           1)},
       {"iso3888_driver", {{"enum", {"preview", "lq_preview"}}}},
       {"iso7401", Object(Json::object())},
       {"iso4138", Object(Json::object())}});
  Json evaluation = Object({{"scenarios", ArrayOf(String("scenario file"))},
                            {"uncertainty", String("uncertainty file")},
                            {"standard_tests", standard_tests}});
  const Json weight = Number(0, 1e6, "");
  Json weights = Object({{"yaw_rate_rms", weight},
                         {"sideslip_violation", weight},
                         {"brake_effort", weight},
                         {"afs_effort", weight},
                         {"chattering", weight},
                         {"speed_loss", weight}});
  const Json margin = Number(-100, 100, "km/h");
  const Json limits = {{"type", "object"},
                       {"additionalProperties", Number(1e-6, 3.2, "rad")},
                       {"description", "scenario name: limit"}};
  const Json rms_limits = {{"type", "object"},
                           {"additionalProperties", Number(1e-6, 10, "rad/s")},
                           {"description", "scenario name: limit"}};
  Json requirements =
      Object({{"fmvss126_compliant", Boolean()},
              {"iso3888_margin_kmh",
               {{"oneOf",
                 {margin, Object({{"iso3888_1", margin}, {"iso3888_2", margin}},
                                 {"iso3888_1", "iso3888_2"})}}}},
              {"no_spin", {{"oneOf", {{{"const", "all"}}, ArrayOf(String("scenario name"))}}}},
              {"max_wheel_lock_s", Number(0.001, 100, "s")},
              {"peak_beta_rad", limits},
              {"peak_beta_rad_nominal_plant", limits},
              {"yaw_rate_rms_radps_nominal_plant", rms_limits},
              {"peak_beta_rad_as_shipped", limits},
              {"yaw_rate_rms_radps_as_shipped", rms_limits},
              {"iso7401_yaw_gain_floor", Number(0, 10, "")},
              {"iso7401_yaw_gain_of", Enum({"uncontrolled", "neutral_steer"})},
              {"iso4138_max_ay_floor", Number(0, 2, "")}});
  Json search = Object({{"algorithm", String("GLOBAL or GLOBAL+LOCAL (NLopt names)")},
                        {"max_evaluations", Integer(1, 10000000)},
                        {"seed", Integer(0, 2147483647)},
                        {"time_budget_s", Number(0, 1e7, "s")},
                        {"global_share", Number(0, 1, "")},
                        {"fmvss126_critical_runs", Integer(1, 1000)}});
  return Document("design_spec", "yawlab design spec for tune --spec (docs/file-formats.md)",
                  Object({{"name", String()},
                          {"description", String()},
                          {"start_controller", String("controller file")},
                          {"variables", ArrayOf(variable, 1)},
                          {"evaluation", evaluation},
                          {"cost_weights", weights},
                          {"requirements", requirements},
                          {"search", search}},
                         {"name", "start_controller", "variables", "evaluation"}));
}

struct Kind {
  const char* name;
  Json (*make)();
};
const Kind kKinds[] = {{"vehicle", VehicleSchema},
                       {"scenario", ScenarioSchema},
                       {"controller", ControllerSchema},
                       {"uncertainty", UncertaintySchema},
                       {"design_spec", DesignSpecSchema}};

TEST(Schemas, TheCommittedSchemasAreWhatTheLoadersTablesGive) {
  const char* write_dir = std::getenv("YAWLAB_WRITE_SCHEMAS");
  for (const Kind& kind : kKinds) {
    const std::string text = kind.make().dump(2) + "\n";
    const std::string file = std::string(kind.name) + ".schema.json";
    if (write_dir != nullptr) {
      std::ofstream(std::string(write_dir) + "/" + file) << text;
      continue;
    }
    EXPECT_EQ(test::Slurp(kSchemaDir + "/" + file), text)
        << "docs/schemas/" << file << " is stale: regenerate with YAWLAB_WRITE_SCHEMAS="
        << "$PWD/docs/schemas build/tests/docs_schemas_test";
  }
}

// Every vehicle field the schema requires the loader requires, and no other (the shorthand pairs
// are required as a pair or as their shorthand).
TEST(Schemas, AVehicleFieldIsRequiredExactlyWhenTheLoaderRequiresIt) {
  const Json params = VehicleSchema()["properties"]["params"];
  const std::set<std::string> required(params["required"].begin(), params["required"].end());
  int optional = 0;
  for (const std::string& field : VehicleFieldNames()) {
    if (IsShorthandAxleKey(field)) {
      EXPECT_FALSE(VehicleLoadsWithout(field)) << field;
      continue;
    }
    EXPECT_EQ(required.count(field) == 1, !VehicleLoadsWithout(field)) << field;
    optional += required.count(field) == 0;
  }
  EXPECT_EQ(optional, 5);  // steering_ratio, the actuator's two, the two numerical constants
}

// The scenario schema's numeric bounds are the loader's: on jturn_slippery.json each top-level
// number, each sensor and each steering or friction number of the shipped kinds loads at its
// bound and is rejected one double beyond it.
TEST(Schemas, TheScenarioBoundsAreTheLoadersBounds) {
  const std::string file = kDataDir + "/scenarios/jturn_slippery.json";
  std::ifstream in(file);
  const nlohmann::json base = nlohmann::json::parse(in);
  const Json schema = ScenarioSchema();
  const auto loads = [&](const nlohmann::json& doc) {
    try {
      ReadScenario(doc, file);
      return true;
    } catch (const InputError&) {
      return false;
    }
  };
  ASSERT_TRUE(loads(base));
  int checked = 0;
  // (JSON pointer to the key in the document, its schema, and a setup for keys that need one.)
  struct Case {
    std::string pointer;
    Json schema;
  };
  std::vector<Case> cases;
  for (auto it = schema["properties"].begin(); it != schema["properties"].end(); ++it) {
    if (it.value().value("type", "") == "number") cases.push_back({"/" + it.key(), it.value()});
  }
  for (auto it = schema["properties"]["sensors"]["properties"].begin();
       it != schema["properties"]["sensors"]["properties"].end(); ++it) {
    if (it.value().value("type", "") == "number") {
      cases.push_back({"/sensors/" + it.key(), it.value()});
    }
  }
  cases.push_back(
      {"/friction/friction_coefficient",
       schema["properties"]["friction"]["oneOf"][0]["properties"]["friction_coefficient"]});
  cases.push_back({"/steering/amplitude_sw_deg",
                   schema["properties"]["steering"]["oneOf"][0]["properties"]["amplitude_sw_deg"]});
  for (const Case& c : cases) {
    const nlohmann::json::json_pointer key(c.pointer);
    // Bounds that depend on another key are checked by the loader, not the schema.
    if (c.pointer == "/score_from_s" || c.pointer == "/terminate_beta_deg" ||
        c.pointer == "/controller_dt_s" || c.pointer == "/log_dt_s" || c.pointer == "/dt_s") {
      continue;
    }
    for (const char* bound : {"minimum", "maximum", "exclusiveMinimum"}) {
      if (!c.schema.contains(bound)) continue;
      const double value = c.schema[bound].get<double>();
      const bool exclusive = std::string(bound) == "exclusiveMinimum";
      const double beyond = std::nextafter(value, std::string(bound) == "maximum"
                                                      ? std::numeric_limits<double>::infinity()
                                                      : -std::numeric_limits<double>::infinity());
      nlohmann::json at = base, past = base;
      if (c.pointer == "/duration_s" && std::string(bound) == "minimum") {
        at["score_from_s"] = 0.0;  // score_from_s must lie before the end
        past["score_from_s"] = 0.0;
      }
      at[key] = exclusive ? std::nextafter(value, 1e300) : value;
      past[key] = exclusive ? value : beyond;
      EXPECT_TRUE(loads(at)) << c.pointer << " at its " << bound << " " << value;
      EXPECT_FALSE(loads(past)) << c.pointer << " beyond its " << bound << " " << value;
      ++checked;
    }
  }
  EXPECT_GE(checked, 20);
}

}  // namespace
}  // namespace yawlab
