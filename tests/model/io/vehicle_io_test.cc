#include "model/io/vehicle_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "model/io/json_reader.h"
#include "tests/test_support.h"

namespace yawlab {
namespace {

using test::Contains;
using test::ErrorOf;
using test::RuntimeErrorOf;

using nlohmann::json;

const std::string kPaperSedan = std::string(YAWLAB_DATA_DIR) + "/vehicles/paper_sedan.json";

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// Every field of two parameter sets, bit for bit.
void ExpectSameFields(const VehicleParamsd& a, const VehicleParamsd& b) {
  std::vector<double> values;
  a.Visit([&](const char*, const double& x, const FieldInfo&) { values.push_back(x); });
  size_t i = 0;
  b.Visit([&](const char* name, const double& x, const FieldInfo&) {
    EXPECT_EQ(values[i++], x) << name;
  });
}

// The shipped vehicle file as JSON, for edits.
json PaperSedanJson() { return ParseJsonFile(kPaperSedan); }

std::string ErrorReading(const json& j) {
  return ErrorOf([&] { ReadVehicle(j, "car.json"); });
}

TEST(VehicleIoTest, PaperSedanIsTable1) {
  const NamedVehicle vehicle = LoadNamedVehicle(kPaperSedan);
  EXPECT_EQ(vehicle.name, "paper_sedan");
  EXPECT_TRUE(Contains(vehicle.description, "Table 1"));
  ExpectSameFields(vehicle.params, VehicleParamsd{});
  // Spot checks against the paper's Table 1 itself, not just the header's defaults.
  const VehicleParamsd& p = vehicle.params;
  EXPECT_EQ(p.mass_kg, 1280.0);
  EXPECT_EQ(p.sprung_mass_kg, 1160.0);
  EXPECT_EQ(p.cg_to_front_axle_m, 1.203);
  EXPECT_EQ(p.cg_to_rear_axle_m, 1.217);
  EXPECT_EQ(p.yaw_inertia_kgm2, 2500.0);
  EXPECT_EQ(p.roll_inertia_kgm2, 750.0);
  EXPECT_EQ(p.front_cornering_stiffness_N_per_rad, 40000.0);
  EXPECT_EQ(p.front_longitudinal_stiffness_N, 50000.0);
  EXPECT_EQ(p.front_roll_stiffness_ratio, 0.444);
  EXPECT_EQ(p.front_roll_steer_rad_per_rad, -0.2);
  EXPECT_EQ(p.roll_damping_Nms_per_rad, 2600.0);
  EXPECT_EQ(p.steering_ratio, 20.0);
}

TEST(VehicleIoTest, ShippedFileIsWhatVehicleToJsonWrites) {
  const NamedVehicle vehicle = LoadNamedVehicle(kPaperSedan);
  EXPECT_EQ(ReadAll(kPaperSedan), VehicleToJson(vehicle.params, vehicle.name, vehicle.description));
}

TEST(VehicleIoTest, RoundTripIsBitExact) {
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 50; ++trial) {
    VehicleParamsd params;
    // Random values inside each range, with full 53-bit mantissas.
    params.Visit([&](const char*, double& x, const FieldInfo& info) {
      x = std::uniform_real_distribution<double>(info.min, info.max)(rng);
    });
    // ... made physically consistent: m_s <= m, h_c <= h, (m_s h_c)^2 < m I_xx.
    params.mass_kg = std::max(params.mass_kg, 1000.0);
    params.sprung_mass_kg = 0.9 * params.mass_kg;
    params.roll_arm_m = 0.05 * params.cg_height_m;
    params.roll_inertia_kgm2 = std::max(params.roll_inertia_kgm2, 1e5);
    const std::string text = VehicleToJson(params, "random", "trial " + std::to_string(trial));
    const NamedVehicle back = ReadNamedVehicle(ParseJsonText(text, "random.json"), "random.json");
    EXPECT_EQ(back.name, "random");
    EXPECT_EQ(back.description, "trial " + std::to_string(trial));
    ExpectSameFields(params, back.params);
    EXPECT_EQ(VehicleToJson(back.params, back.name, back.description), text);
  }
}

TEST(VehicleIoTest, LastThreeFieldsDefault) {
  json j = PaperSedanJson();
  j["params"].erase("steering_ratio");
  j["params"].erase("min_speed_mps");
  j["params"].erase("accel_filter_time_constant_s");
  j["params"]["mass_kg"] = 1500.0;
  const VehicleParamsd p = ReadVehicle(j, "car.json");
  EXPECT_EQ(p.mass_kg, 1500.0);
  EXPECT_EQ(p.steering_ratio, VehicleParamsd{}.steering_ratio);
  EXPECT_EQ(p.min_speed_mps, VehicleParamsd{}.min_speed_mps);
  EXPECT_EQ(p.accel_filter_time_constant_s, VehicleParamsd{}.accel_filter_time_constant_s);
}

TEST(VehicleIoTest, EveryOtherFieldIsRequired) {
  VehicleParamsd{}.Visit([&](const char* name, const double&, const FieldInfo& info) {
    const std::string field = name;
    if (field == "steering_ratio" || field == "min_speed_mps" ||
        field == "accel_filter_time_constant_s" || field == "steering_delay_s" ||
        field == "steering_lag_time_constant_s") {
      return;
    }
    json j = PaperSedanJson();
    j["params"].erase(field);
    const std::string message = ErrorReading(j);
    EXPECT_TRUE(Contains(message, "car.json: missing required key 'params." + field +
                                      "' (a number in [" + FormatNumberForMessage(info.min) + ", " +
                                      FormatNumberForMessage(info.max) + "]"));
  });
}

TEST(VehicleIoTest, OutOfRangeNamesTheUnit) {
  json j = PaperSedanJson();
  j["params"]["mass_kg"] = 60000;
  EXPECT_EQ(ErrorReading(j),
            "car.json: key 'params.mass_kg': expected a number in [100, 50000] kg, got 60000");
  j = PaperSedanJson();
  j["params"]["yaw_inertia_kgm2"] = -1;
  EXPECT_TRUE(Contains(ErrorReading(j),
                       "key 'params.yaw_inertia_kgm2': expected a number in "
                       "[50, 500000] kg*m^2, got -1"));
}

TEST(VehicleIoTest, WrongTypes) {
  json j = PaperSedanJson();
  j["params"]["wheel_radius_m"] = "0.3";
  EXPECT_TRUE(Contains(ErrorReading(j),
                       "car.json: key 'params.wheel_radius_m': expected a number "
                       "in [0.1, 1.5] m, got \"0.3\""));
  j = PaperSedanJson();
  j["params"]["gravity_mps2"] = nullptr;
  EXPECT_TRUE(Contains(ErrorReading(j), "key 'params.gravity_mps2'"));
  j = PaperSedanJson();
  j["name"] = 7;
  EXPECT_TRUE(Contains(ErrorReading(j), "car.json: key 'name': expected a string, got 7"));
  j = PaperSedanJson();
  j["params"] = json::array();
  EXPECT_TRUE(Contains(ErrorReading(j), "car.json: key 'params': expected an object"));
}

TEST(VehicleIoTest, UnknownKeysSuggestTheField) {
  json j = PaperSedanJson();
  j["params"]["steering_raito"] = 16.0;
  EXPECT_EQ(ErrorReading(j),
            "car.json: unknown key 'params.steering_raito' (did you mean 'steering_ratio'?)");
  j = PaperSedanJson();
  j["params"].erase("cg_height_m");
  j["params"]["cg_height"] = 0.55;
  EXPECT_TRUE(Contains(ErrorReading(j),
                       "car.json: unknown key 'params.cg_height' (did you mean 'cg_height_m'?)"));
  j = PaperSedanJson();
  j["colour"] = "red";
  EXPECT_TRUE(Contains(ErrorReading(j), "car.json: unknown key 'colour'"));
}

TEST(VehicleIoTest, PhysicalCrossChecks) {
  json j = PaperSedanJson();
  j["params"]["sprung_mass_kg"] = 1300.0;
  EXPECT_TRUE(Contains(ErrorReading(j),
                       "car.json: key 'params.sprung_mass_kg': sprung_mass_kg = "
                       "1300 kg exceeds mass_kg = 1280 kg"));
  j = PaperSedanJson();
  j["params"]["roll_arm_m"] = 0.6;
  EXPECT_TRUE(Contains(ErrorReading(j),
                       "key 'params.roll_arm_m': roll_arm_m = 0.6 m exceeds "
                       "cg_height_m = 0.5 m"));
  // (1160 * 0.5)^2 = 336400 >= 1280 * 10 = 12800.
  j = PaperSedanJson();
  j["params"]["roll_arm_m"] = 0.5;
  j["params"]["roll_inertia_kgm2"] = 10.0;
  const std::string message = ErrorReading(j);
  EXPECT_TRUE(Contains(message,
                       "car.json: key 'params.roll_inertia_kgm2': lateral/roll mass "
                       "matrix is not positive definite"));
  EXPECT_TRUE(Contains(message, "336400"));
  EXPECT_TRUE(Contains(message, "12800"));
}

TEST(VehicleIoTest, EmbeddedVehicleNamesItsKeyPrefix) {
  json scenario;
  scenario["vehicle"] = PaperSedanJson();
  scenario["vehicle"]["params"]["mass_kg"] = true;
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadVehicle(scenario["vehicle"], "s.json", "vehicle"); }),
                       "s.json: key 'vehicle.params.mass_kg': expected a number"));
}

TEST(VehicleIoTest, MissingAndBrokenFiles) {
  EXPECT_TRUE(Contains(ErrorOf([] { LoadVehicle("/nonexistent/car.json"); }),
                       "/nonexistent/car.json: cannot open file"));
  const std::string path =
      ::testing::TempDir() + "vehicle_io_test_" + std::to_string(::getpid()) + ".json";
  std::string text = ReadAll(kPaperSedan);
  std::ofstream(path) << text.substr(0, text.size() / 2);
  const std::string message = ErrorOf([&] { LoadVehicle(path); });
  std::remove(path.c_str());
  EXPECT_TRUE(Contains(message, path + ":"));
  EXPECT_TRUE(Contains(message, "truncated"));
}

TEST(VehicleIoTest, CheckVehicleOnAPlant) {
  VehicleParamsd plant;
  plant.gravity_mps2 = 14.7;
  EXPECT_TRUE(
      Contains(ErrorOf([&] { CheckVehicle(plant, "s.json", "plant_factors", "the plant's"); }),
               "s.json: key 'plant_factors.gravity_mps2': the plant's gravity_mps2 = 14.7 "
               "m/s^2 is outside [9, 10.5]"));
  EXPECT_NO_THROW(CheckVehicle(VehicleParamsd{}, "s.json", "params"));
}

// The per-axle tire keys (issue #10): the old single keys still load, as both axles alike.
TEST(VehicleIoTest, OldSingleTireKeysSetBothAxles) {
  json j = PaperSedanJson();
  json& params = j["params"];
  for (const char* axle : {"front_", "rear_"}) {
    params.erase(std::string(axle) + "cornering_stiffness_N_per_rad");
    params.erase(std::string(axle) + "longitudinal_stiffness_N");
  }
  params["cornering_stiffness_N_per_rad"] = 31000.0;
  params["longitudinal_stiffness_N"] = 52000.0;
  const VehicleParamsd p = ReadVehicle(j, "old.json");
  EXPECT_EQ(p.front_cornering_stiffness_N_per_rad, 31000.0);
  EXPECT_EQ(p.rear_cornering_stiffness_N_per_rad, 31000.0);
  EXPECT_EQ(p.front_longitudinal_stiffness_N, 52000.0);
  EXPECT_EQ(p.rear_longitudinal_stiffness_N, 52000.0);
  // A file is written with the per-axle keys only.
  const std::string text = VehicleToJson(p, "old", "");
  EXPECT_FALSE(Contains(text, "\"cornering_stiffness_N_per_rad\""));
  EXPECT_TRUE(Contains(text, "\"rear_cornering_stiffness_N_per_rad\": 31000.0"));
}

TEST(VehicleIoTest, SingleAndAxleTireKeysTogetherAreAnErrorNamingBoth) {
  json j = PaperSedanJson();
  j["params"]["cornering_stiffness_N_per_rad"] = 40000.0;
  const std::string e = ErrorReading(j);
  EXPECT_TRUE(Contains(e, "car.json: key 'params.cornering_stiffness_N_per_rad'")) << e;
  EXPECT_TRUE(Contains(e, "front_cornering_stiffness_N_per_rad")) << e;
}

TEST(VehicleIoTest, MissingAxleKeyIsNamed) {
  json j = PaperSedanJson();
  j["params"].erase("rear_cornering_stiffness_N_per_rad");
  const std::string e = ErrorReading(j);
  EXPECT_TRUE(Contains(e, "params.rear_cornering_stiffness_N_per_rad")) << e;
}

TEST(VehicleIoTest, SteeringActuatorAndDrivenAxleDefaultAndRoundTrip) {
  const VehicleParamsd paper = LoadVehicle(kPaperSedan);
  EXPECT_EQ(paper.steering_delay_s, 0.0);
  EXPECT_EQ(paper.steering_lag_time_constant_s, 0.0);
  EXPECT_EQ(paper.driven_axle, DrivenAxle::kAll);
  json j = PaperSedanJson();
  j["params"]["steering_delay_s"] = 0.05;
  j["params"]["steering_lag_time_constant_s"] = 0.08;
  j["params"]["driven_axle"] = "rear";
  const VehicleParamsd p = ReadVehicle(j, "car.json");
  EXPECT_EQ(p.steering_delay_s, 0.05);
  EXPECT_EQ(p.steering_lag_time_constant_s, 0.08);
  EXPECT_EQ(p.driven_axle, DrivenAxle::kRear);
  const VehicleParamsd back = ReadVehicle(json::parse(VehicleToJson(p, "x", "")), "x.json");
  ExpectSameFields(p, back);
  EXPECT_EQ(back.driven_axle, DrivenAxle::kRear);
  j["params"]["driven_axle"] = "rwd";
  const std::string e = ErrorReading(j);
  EXPECT_TRUE(Contains(e, "params.driven_axle")) << e;
  EXPECT_TRUE(Contains(e, "rear")) << e;
}

}  // namespace
}  // namespace yawlab
