// Input-validation audit of every key of every file kind (vehicle, scenario, controller,
// uncertainty set): a shipped file with that one key given a value of the wrong type, or a value
// just or far outside its range, must be rejected with an InputError whose message is
// "FILE: key 'FULL.KEY.PATH': ..." (model/io/errors.h). The ranges come from the loaders' own
// field lists where there is one (VehicleParams::Visit's FieldInfo, the controller's
// NumericFields), otherwise from the formats scenario_io.h and controller_io.h document, and where
// those give none (sensor noise, the log and controller steps, the uncertainty corners) from the
// limits the loaders enforce today. Each test also checks that it audits every key its base files
// use, so that a key added later cannot be left out.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "control/io/controller_io.h"
#include "model/io/errors.h"
#include "model/io/vehicle_io.h"
#include "model/vehicle_params.h"
#include "sim/io/scenario_io.h"
#include "tuning/uncertainty.h"

namespace yawlab {
namespace {

using nlohmann::json;

const std::string kDataDir = YAWLAB_DATA_DIR;
const std::string kSedan = kDataDir + "/vehicles/paper_sedan.json";
constexpr double kInf = std::numeric_limits<double>::infinity();

enum class Kind { kVehicle, kScenario, kController, kUncertainty };

// One edit of a base document: the key (dotted path, `[i]` for array elements) gets `value`.
struct Edit {
  std::string key;
  json value;
};

// The edits a numeric key with range [min, max] must reject: a string, and values just (the next
// double) and far (one range width) outside each finite end.
void AddNumber(std::vector<Edit>* edits, const std::string& key, double min, double max) {
  edits->push_back({key, "12"});
  const double span = std::isfinite(max - min) && max > min ? max - min : 1.0;
  if (std::isfinite(min)) {
    edits->push_back({key, std::nextafter(min, -kInf)});
    edits->push_back({key, min - span});
  }
  if (std::isfinite(max)) {
    edits->push_back({key, std::nextafter(max, kInf)});
    edits->push_back({key, max + span});
  }
}

// A string key: a number instead, and (for an enumeration) a value outside it.
void AddString(std::vector<Edit>* edits, const std::string& key, bool enumerated = false) {
  edits->push_back({key, 5});
  if (enumerated) edits->push_back({key, "no_such_value"});
}

// "a.b[1].c" -> the JSON pointer /a/b/1/c.
json::json_pointer Pointer(const std::string& key) {
  std::string pointer;
  for (const char c : key) {
    if (c == '.' || c == '[') {
      pointer += '/';
    } else if (c != ']') {
      pointer += c;
    }
  }
  return json::json_pointer("/" + pointer);
}

// Every key path of `value` that leads to a non-object (arrays of objects are entered), except
// those under `skip` ("provenance": any object, not interpreted).
void LeafKeys(const json& value, const std::string& prefix, const std::string& skip,
              std::set<std::string>* keys) {
  if (prefix == skip && !skip.empty()) return;
  if (value.is_object() && !(value.empty() && !prefix.empty())) {
    for (const auto& item : value.items()) {
      LeafKeys(item.value(), prefix.empty() ? item.key() : prefix + "." + item.key(), skip, keys);
    }
  } else if (value.is_array() && !value.empty() && value[0].is_object()) {
    keys->insert(prefix);
    for (size_t i = 0; i < value.size(); ++i) {
      LeafKeys(value[i], prefix + "[" + std::to_string(i) + "]", skip, keys);
    }
  } else {
    keys->insert(prefix);
  }
}

// Whether `message` is "PREFIX...": an InputError message that names the file and the key path.
::testing::AssertionResult StartsWith(const std::string& message, const std::string& prefix) {
  if (!message.empty() && message.rfind(prefix, 0) == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "\n  message:  " << (message.empty() ? "(none: the file loaded)" : message)
         << "\n  expected: " << prefix << "...";
}

json Read(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

class KeyAuditTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = ::testing::TempDir() + "key_audit_XXXXXX";
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }

  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    std::ofstream out(path, std::ios::binary);
    out << text;
    out.close();
    EXPECT_TRUE(out) << path;
    return path;
  }

  // Writes `doc` to a fresh file; the loader's InputError message, or "" after a test failure if
  // it loads or throws anything else.
  std::string ErrorOf(Kind kind, const json& doc, std::string* path) {
    *path = Write("variant_" + std::to_string(++count_) + ".json", doc.dump(2));
    try {
      switch (kind) {
        case Kind::kVehicle:
          LoadNamedVehicle(*path);
          break;
        case Kind::kScenario:
          LoadScenario(*path);
          break;
        case Kind::kController:
          LoadControllerSpec(*path);
          break;
        case Kind::kUncertainty:
          LoadUncertaintySet(*path);
          break;
      }
    } catch (const InputError& e) {
      return e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
      return "";
    }
    return "";
  }

  // The base must load as it is; every edit of it must be rejected, naming file and key path.
  void ExpectEveryEditRejected(Kind kind, const json& base, const std::vector<Edit>& edits) {
    std::string path;
    const std::string base_error = ErrorOf(kind, base, &path);
    ASSERT_EQ(base_error, "") << "the unedited base does not load";
    for (const Edit& edit : edits) {
      json doc = base;
      doc[Pointer(edit.key)] = edit.value;
      const std::string message = ErrorOf(kind, doc, &path);
      EXPECT_TRUE(StartsWith(message, path + ": key '" + edit.key + "'"))
          << "key '" << edit.key << "' = " << edit.value.dump();
    }
    ++audits_;
  }

  // Every key `base` uses is among the edited ones.
  static void ExpectEveryKeyAudited(const json& base, const std::vector<Edit>& edits,
                                    const std::string& skip = "") {
    std::set<std::string> used, audited;
    LeafKeys(base, "", skip, &used);
    for (const Edit& edit : edits) audited.insert(edit.key);
    for (const std::string& key : used) {
      EXPECT_EQ(audited.count(key), 1u) << "key '" << key << "' of the base is not audited";
    }
  }

  std::string dir_;
  int count_ = 0;
  int audits_ = 0;
};

// ----- vehicles -----

std::vector<Edit> VehicleEdits(const std::string& prefix) {
  std::vector<Edit> edits;
  AddString(&edits, prefix + "name");
  edits.push_back({prefix + "name", ""});
  AddString(&edits, prefix + "description");
  edits.push_back({prefix + "params", "12"});
  VehicleParamsd().Visit([&](const char* name, const double&, const FieldInfo& info) {
    AddNumber(&edits, prefix + "params." + name, info.min, info.max);
  });
  AddString(&edits, prefix + "params.driven_axle");
  edits.push_back({prefix + "params.driven_axle", "rwd"});
  return edits;
}

TEST_F(KeyAuditTest, VehicleEveryKey) {
  const json base = Read(kSedan);
  const std::vector<Edit> edits = VehicleEdits("");
  ExpectEveryKeyAudited(base, edits);
  ExpectEveryEditRejected(Kind::kVehicle, base, edits);
  EXPECT_GE(edits.size(), 5u * VehicleParamsd::kFieldCount);
}

// ----- scenarios -----

// A shipped scenario whose vehicle reference resolves from the temporary folder.
json ShippedScenario(const std::string& name) {
  json doc = Read(kDataDir + "/scenarios/" + name + ".json");
  doc["vehicle"] = kSedan;
  return doc;
}

// A friction or steering object of one type, and the edits of every key it takes.
struct ObjectCase {
  json object;
  std::vector<Edit> edits;
};

std::vector<ObjectCase> ObjectCases(const std::string& table_csv) {
  const double kTime = 600, kSteer = 720;
  std::vector<ObjectCase> cases;
  using Ranges = std::vector<std::pair<std::string, std::pair<double, double>>>;
  auto add = [&](const json& steering, const Ranges& ranges) {
    ObjectCase c{steering, {}};
    AddString(&c.edits, "steering.type", /*enumerated=*/true);
    for (const auto& [key, range] : ranges) {
      AddNumber(&c.edits, "steering." + key, range.first, range.second);
    }
    cases.push_back(c);
  };
  add({{"type", "ramp"}, {"start_s", 1.0}, {"end_s", 1.5}, {"amplitude_sw_deg", 80.0}},
      {{"start_s", {0, kTime}}, {"end_s", {0, kTime}}, {"amplitude_sw_deg", {-kSteer, kSteer}}});
  add({{"type", "step"}, {"start_s", 1.0}, {"amplitude_sw_deg", 30.0}, {"rate_deg_per_s", 500.0}},
      {{"start_s", {0, kTime}},
       {"amplitude_sw_deg", {-kSteer, kSteer}},
       {"rate_deg_per_s", {0, 1e5}}});
  add({{"type", "sine"},
       {"start_s", 1.0},
       {"amplitude_sw_deg", 60.0},
       {"period_s", 2.0},
       {"cycles", 1.5}},
      {{"start_s", {0, kTime}},
       {"amplitude_sw_deg", {-kSteer, kSteer}},
       {"period_s", {1e-3, kTime}},
       {"cycles", {0.01, 1000}}});
  add({{"type", "paper_dlc"},
       {"start_s", 1.0},
       {"amplitude_sw_deg", 90.0},
       {"period_s", 2.5},
       {"pause_s", 1.0}},
      {{"start_s", {0, kTime}},
       {"amplitude_sw_deg", {-kSteer, kSteer}},
       {"period_s", {1e-3, kTime}},
       {"pause_s", {0, kTime}}});
  add({{"type", "sine_with_dwell"},
       {"start_s", 1.0},
       {"amplitude_sw_deg", 100.0},
       {"frequency_hz", 0.7},
       {"dwell_s", 0.5}},
      {{"start_s", {0, kTime}},
       {"amplitude_sw_deg", {-kSteer, kSteer}},
       {"frequency_hz", {0.01, 100}},
       {"dwell_s", {0, kTime}}});
  add({{"type", "increasing"},
       {"start_s", 1.0},
       {"rate_deg_per_s", 13.5},
       {"amplitude_sw_deg", 270.0}},
      {{"start_s", {0, kTime}},
       {"rate_deg_per_s", {-1e4, 1e4}},
       {"amplitude_sw_deg", {-kSteer, kSteer}}});
  cases.back().edits.push_back({"steering.rate_deg_per_s", 0.0});
  add({{"type", "table"}, {"csv", table_csv}}, {});
  AddString(&cases.back().edits, "steering.csv");
  cases.back().edits.push_back({"steering.csv", "no_such_table.csv"});
  cases.back().edits.push_back({"steering.csv", ""});
  // Cross-key checks: a ramp ending before it starts.
  cases.front().edits.push_back({"steering.end_s", 0.5});
  return cases;
}

// The friction objects of every type, with their keys and ranges.
std::vector<ObjectCase> FrictionCases() {
  const double kMinMu = 0.05, kMaxMu = 1.5;
  std::vector<ObjectCase> cases;
  auto common = [](std::vector<Edit>* edits) {
    AddString(edits, "friction.type", /*enumerated=*/true);
    AddNumber(edits, "friction.right_side_factor", 0.05, 20);
  };
  ObjectCase uniform{{{"type", "uniform"}, {"friction_coefficient", 0.4}}, {}};
  common(&uniform.edits);
  AddNumber(&uniform.edits, "friction.friction_coefficient", kMinMu, kMaxMu);
  cases.push_back(uniform);
  ObjectCase time_step{{{"type", "time_step"},
                        {"friction_coefficient", 0.9},
                        {"friction_after", 0.2},
                        {"switch_time_s", 3.0},
                        {"right_side_factor", 0.5}},
                       {}};
  common(&time_step.edits);
  AddNumber(&time_step.edits, "friction.friction_coefficient", kMinMu, kMaxMu);
  AddNumber(&time_step.edits, "friction.friction_after", kMinMu, kMaxMu);
  AddNumber(&time_step.edits, "friction.switch_time_s", 0, 600);
  cases.push_back(time_step);
  ObjectCase zones{json::parse(R"({"type": "zones", "zones": [
                        {"start_x_m": 0, "friction_coefficient": 0.8},
                        {"start_x_m": 50, "friction_coefficient": 0.3}]})"),
                   {}};
  common(&zones.edits);
  zones.edits.push_back({"friction.zones", "12"});
  zones.edits.push_back({"friction.zones", json::array()});
  for (const char* i : {"0", "1"}) {
    const std::string zone = std::string("friction.zones[") + i + "]";
    zones.edits.push_back({zone, "12"});
    AddNumber(&zones.edits, zone + ".start_x_m", -1e6, 1e6);
    AddNumber(&zones.edits, zone + ".friction_coefficient", kMinMu, kMaxMu);
  }
  zones.edits.push_back({"friction.zones[1].start_x_m", 0.0});  // not increasing
  cases.push_back(zones);
  return cases;
}

std::vector<Edit> ScenarioTopLevelEdits() {
  std::vector<Edit> edits;
  AddString(&edits, "name");
  edits.push_back({"name", ""});
  AddString(&edits, "description");
  AddString(&edits, "vehicle");
  edits.push_back({"vehicle", "no_such_vehicle.json"});
  edits.push_back({"vehicle", ""});
  edits.push_back({"plant_factors", "12"});
  edits.push_back({"friction", "12"});
  edits.push_back({"steering", "12"});
  edits.push_back({"sensors", "12"});
  AddNumber(&edits, "initial_speed_mps", 0.5, 80);
  edits.push_back({"initial_speed_mps", 0.5});  // (0.5, 80]
  AddNumber(&edits, "duration_s", 0.01, 600);
  AddNumber(&edits, "dt_s", 1e-5, 0.01);
  for (const char* step : {"controller_dt_s", "log_dt_s"}) {
    AddNumber(&edits, step, 1e-5, 10);
    edits.push_back({step, 0.0015});  // not a multiple of dt_s = 0.001
  }
  AddNumber(&edits, "score_from_s", 0, 600);
  edits.push_back({"score_from_s", 8.0});  // [0, duration_s = 8)
  AddNumber(&edits, "spin_beta_deg", 0.1, 90);
  AddNumber(&edits, "terminate_beta_deg", 15, 180);  // [spin_beta_deg = 15, 180]
  AddNumber(&edits, "drive_torque_Nm", -5000, 5000);
  return edits;
}

std::vector<Edit> SensorEdits() {
  std::vector<Edit> edits;
  AddNumber(&edits, "sensors.yaw_rate_noise_radps", 0, 1);
  AddNumber(&edits, "sensors.yaw_rate_bias_radps", -1, 1);
  AddNumber(&edits, "sensors.ay_noise_mps2", 0, 10);
  AddNumber(&edits, "sensors.ay_bias_mps2", -10, 10);
  AddNumber(&edits, "sensors.ax_noise_mps2", 0, 10);
  AddNumber(&edits, "sensors.ax_bias_mps2", -10, 10);
  AddNumber(&edits, "sensors.speed_noise_mps", 0, 10);
  AddNumber(&edits, "sensors.wheel_speed_noise_radps", 0, 100);
  AddNumber(&edits, "sensors.seed", 0, 2147483647);
  edits.push_back({"sensors.seed", 1.5});
  return edits;
}

json WithSensors(json doc) {
  doc["sensors"] = {
      {"yaw_rate_noise_radps", 0.002}, {"yaw_rate_bias_radps", 0.001},   {"ay_noise_mps2", 0.05},
      {"ay_bias_mps2", 0.02},          {"ax_noise_mps2", 0.05},          {"ax_bias_mps2", 0.0},
      {"speed_noise_mps", 0.05},       {"wheel_speed_noise_radps", 0.1}, {"seed", 7}};
  return doc;
}

TEST_F(KeyAuditTest, ScenarioTopLevelKeysAndSensors) {
  const json base = WithSensors(ShippedScenario("jturn_slippery"));
  std::vector<Edit> edits = ScenarioTopLevelEdits();
  for (const Edit& edit : SensorEdits()) edits.push_back(edit);
  // plant_factors, friction and steering have their own tests.
  std::vector<Edit> covered = edits;
  for (const auto& [key, value] : base["plant_factors"].items()) {
    covered.push_back({"plant_factors." + key, 1.0});
  }
  for (const auto& [key, value] : base["friction"].items()) {
    covered.push_back({"friction." + key, 1.0});
  }
  for (const auto& [key, value] : base["steering"].items()) {
    covered.push_back({"steering." + key, 1.0});
  }
  ExpectEveryKeyAudited(base, covered);
  ExpectEveryEditRejected(Kind::kScenario, base, edits);
}

TEST_F(KeyAuditTest, ScenarioPlantFactors) {
  const json base = ShippedScenario("jturn_slippery");
  std::vector<Edit> edits;
  VehicleParamsd().Visit([&](const char* name, const double&, const FieldInfo&) {
    AddNumber(&edits, std::string("plant_factors.") + name, 0.1, 10);
  });
  ExpectEveryEditRejected(Kind::kScenario, base, edits);
}

TEST_F(KeyAuditTest, ScenarioEmbeddedVehicle) {
  json base = ShippedScenario("jturn_slippery");
  base["vehicle"] = Read(kSedan);
  const std::vector<Edit> edits = VehicleEdits("vehicle.");
  ExpectEveryEditRejected(Kind::kScenario, base, edits);
}

TEST_F(KeyAuditTest, ScenarioEveryFrictionType) {
  for (const ObjectCase& c : FrictionCases()) {
    SCOPED_TRACE("friction type " + c.object["type"].get<std::string>());
    json base = ShippedScenario("jturn_slippery");
    base["friction"] = c.object;
    ExpectEveryKeyAudited(base["friction"], [&] {
      std::vector<Edit> stripped;
      for (const Edit& e : c.edits) stripped.push_back({e.key.substr(9), e.value});
      return stripped;
    }());
    ExpectEveryEditRejected(Kind::kScenario, base, c.edits);
  }
  EXPECT_EQ(audits_, 3);
}

TEST_F(KeyAuditTest, ScenarioEverySteeringType) {
  const std::string table = Write("steer_table.csv", "t_s,steer_sw_deg\n0,0\n1,0\n2,90\n");
  for (const ObjectCase& c : ObjectCases("steer_table.csv")) {
    SCOPED_TRACE("steering type " + c.object["type"].get<std::string>());
    json base = ShippedScenario("jturn_slippery");
    base["steering"] = c.object;
    ExpectEveryKeyAudited(base["steering"], [&] {
      std::vector<Edit> stripped;
      for (const Edit& e : c.edits) stripped.push_back({e.key.substr(9), e.value});
      return stripped;
    }());
    ExpectEveryEditRejected(Kind::kScenario, base, c.edits);
  }
  EXPECT_EQ(audits_, 7);
}

TEST_F(KeyAuditTest, ScenarioTableRowsOutOfRange) {
  // The table's cells are values too: a steering angle beyond two turns names its file and line.
  Write("steer_wide.csv", "t_s,steer_sw_deg\n0,0\n1,721\n");
  json doc = ShippedScenario("jturn_slippery");
  doc["steering"] = {{"type", "table"}, {"csv", "steer_wide.csv"}};
  std::string path;
  const std::string message = ErrorOf(Kind::kScenario, doc, &path);
  const std::string csv =
      (std::filesystem::path(dir_) / "steer_wide.csv").lexically_normal().string();
  EXPECT_TRUE(StartsWith(message, csv + ":3: column 'steer_sw_deg'"));
  EXPECT_NE(message.find(path), std::string::npos) << message;
}

// ----- controllers -----

std::vector<Edit> ControllerEdits(const std::string& type) {
  std::vector<Edit> edits;
  AddString(&edits, "type", /*enumerated=*/true);
  AddString(&edits, "name");
  AddString(&edits, "description");
  edits.push_back({"provenance", "12"});
  edits.push_back({"friction_belief", "12"});
  edits.push_back({"friction_belief", "estimate"});
  edits.push_back({"friction_belief", false});
  edits.push_back({"friction_belief", std::nextafter(0.05, -kInf)});
  edits.push_back({"friction_belief", std::nextafter(1.5, kInf)});
  const std::vector<std::string> sections =
      type == "msmc" ? std::vector<std::string>{"phase_plane", "slip_controller", "observer",
                                                "upper_layer", "allocation",      "actuators"}
                     : std::vector<std::string>{"phase_plane", "slip_controller", "observer",
                                                "adaptation",  "allocation",      "actuators"};
  for (const std::string& section : sections) edits.push_back({section, "12"});
  edits.push_back({"friction_estimator", "12"});
  if (type == "msmc") {
    AddString(&edits, "coordination", /*enumerated=*/true);
    AddString(&edits, "gain_placement", /*enumerated=*/true);
    edits.push_back({"reference_roll_steer", "12"});
    AddString(&edits, "reference_dynamics", /*enumerated=*/true);
    AddString(&edits, "upper_layer.sideslip_channel", /*enumerated=*/true);
  } else {
    AddString(&edits, "allocation_mode", /*enumerated=*/true);
  }
  ControllerSpec spec;
  spec.type = type;
  for (const SpecField& f : NumericFields(&spec)) AddNumber(&edits, f.path, f.min, f.max);
  AddNumber(&edits, "actuators.afs_max_deg", 0, 45);
  AddNumber(&edits, "actuators.afs_rate_max_deg_per_s", 0.1, 10000);
  AddNumber(&edits, "phase_plane.rho_fixed", 0, 1);
  edits.push_back({"phase_plane.rho_fixed", 0.5});  // 0 (AFS only) or 1 (DYC only)
  edits.push_back({"phase_plane.chi_high", 0.0});   // not above chi_low
  AddString(&edits, "phase_plane.boundary", /*enumerated=*/true);
  edits.push_back({"friction_estimator.initial_mu", 0.05});  // below min_mu
  edits.push_back({"observer.saturation_weighting", "12"});
  AddString(&edits, "observer.beta_source", /*enumerated=*/true);
  return edits;
}

TEST_F(KeyAuditTest, ControllerMsmcEveryKey) {
  const json base = Read(kDataDir + "/controllers/msmc_default.json");
  const std::vector<Edit> edits = ControllerEdits("msmc");
  ExpectEveryKeyAudited(base, edits, "provenance");
  ExpectEveryEditRejected(Kind::kController, base, edits);
}

TEST_F(KeyAuditTest, ControllerMacEveryKey) {
  const json base = Read(kDataDir + "/controllers/mac_default.json");
  const std::vector<Edit> edits = ControllerEdits("mac");
  ExpectEveryKeyAudited(base, edits, "provenance");
  ExpectEveryEditRejected(Kind::kController, base, edits);
}

TEST_F(KeyAuditTest, ControllerEveryShippedFileIsCovered) {
  for (const auto& entry : std::filesystem::directory_iterator(kDataDir + "/controllers")) {
    SCOPED_TRACE(entry.path().string());
    const json base = Read(entry.path().string());
    ExpectEveryKeyAudited(base, ControllerEdits(base["type"].get<std::string>()), "provenance");
  }
}

// ----- uncertainty sets -----

TEST_F(KeyAuditTest, UncertaintyEveryKey) {
  const json base = Read(kDataDir + "/uncertainty/paper_corners.json");
  std::vector<Edit> edits;
  AddString(&edits, "name");
  AddString(&edits, "description");
  edits.push_back({"corners", "12"});
  edits.push_back({"corners", json::array()});
  std::vector<Edit> covered;
  for (size_t i = 0; i < base["corners"].size(); ++i) {
    const std::string corner = "corners[" + std::to_string(i) + "]";
    covered.push_back({corner + ".name", 5});
    covered.push_back({corner + ".friction_offset", 5});
    for (const auto& [key, value] : base["corners"][i]["plant_factors"].items()) {
      covered.push_back({corner + ".plant_factors." + key, 5});
    }
    if (base["corners"][i]["plant_factors"].empty())
      covered.push_back({corner + ".plant_factors", 5});
  }
  // Every key on one corner (the second, so that the index in the path is checked).
  const std::string corner = "corners[1]";
  edits.push_back({corner, "12"});
  AddString(&edits, corner + ".name");
  edits.push_back({corner + ".plant_factors", "12"});
  VehicleParamsd().Visit([&](const char* name, const double&, const FieldInfo&) {
    AddNumber(&edits, corner + ".plant_factors." + name, 0.1, 10);
  });
  AddNumber(&edits, corner + ".friction_offset", -1, 1);
  for (const Edit& e : edits) covered.push_back(e);
  ExpectEveryKeyAudited(base, covered);
  ExpectEveryEditRejected(Kind::kUncertainty, base, edits);
}

}  // namespace
}  // namespace yawlab
