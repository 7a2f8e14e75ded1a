#include "sim/io/scenario_io.h"

#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "model/io/json_reader.h"
#include "model/io/vehicle_io.h"
#include "tests/test_support.h"

namespace yawlab {
namespace {

using test::Contains;
using test::ErrorOf;
using test::RuntimeErrorOf;

using nlohmann::json;

const std::string kDataDir = YAWLAB_DATA_DIR;
const std::string kScenarios = kDataDir + "/scenarios/";
// A scenario "file" in the shipped folder, so that "../vehicles/paper_sedan.json" resolves.
const std::string kEdited = kScenarios + "edited.json";

json Shipped(const std::string& name) { return ParseJsonFile(kScenarios + name + ".json"); }

std::string ErrorReading(const json& j) {
  return ErrorOf([&] { ReadScenario(j, kEdited); });
}

void ExpectPaperPlantFactors(const Scenario& s) {
  const std::map<std::string, double> expected = {{"mass_kg", 1.10},
                                                  {"sprung_mass_kg", 1.10},
                                                  {"yaw_inertia_kgm2", 1.15},
                                                  {"front_cornering_stiffness_N_per_rad", 0.85},
                                                  {"rear_cornering_stiffness_N_per_rad", 0.85},
                                                  {"front_longitudinal_stiffness_N", 0.85},
                                                  {"rear_longitudinal_stiffness_N", 0.85}};
  EXPECT_EQ(s.plant_factors, expected);
  const VehicleParamsd plant = s.Plant();
  EXPECT_DOUBLE_EQ(plant.mass_kg, 1408.0);
  EXPECT_DOUBLE_EQ(plant.sprung_mass_kg, 1276.0);
  EXPECT_DOUBLE_EQ(plant.yaw_inertia_kgm2, 2875.0);
  EXPECT_DOUBLE_EQ(plant.front_cornering_stiffness_N_per_rad, 34000.0);
  EXPECT_DOUBLE_EQ(plant.front_longitudinal_stiffness_N, 42500.0);
  EXPECT_EQ(plant.roll_inertia_kgm2, 750.0);
}

void ExpectCommonDefaults(const Scenario& s) {
  EXPECT_EQ(s.dt_s, 0.001);
  EXPECT_EQ(s.controller_dt_s, 0.001);
  EXPECT_EQ(s.log_dt_s, 0.01);
  EXPECT_EQ(s.score_from_s, 1.0);
  EXPECT_EQ(s.spin_beta_deg, 15.0);
  EXPECT_EQ(s.terminate_beta_deg, 90.0);
  EXPECT_EQ(s.drive_torque_Nm, 0.0);  // coasting, as in the paper
  EXPECT_EQ(s.vehicle.steering_ratio, 20.0);
  EXPECT_EQ(s.vehicle.mass_kg, VehicleParamsd{}.mass_kg);
  EXPECT_EQ(s.friction.right_factor, 1.0);
}

TEST(ScenarioIoTest, DlcGravel) {
  const Scenario s = LoadScenario(kScenarios + "dlc_gravel.json");
  EXPECT_EQ(s.name, "dlc_gravel");
  EXPECT_EQ(s.source_file, kScenarios + "dlc_gravel.json");
  EXPECT_TRUE(Contains(s.description, "section 4.1"));
  EXPECT_EQ(s.initial_speed_mps, 20.0);
  EXPECT_EQ(s.friction.kind, FrictionMap::Kind::kUniform);
  EXPECT_EQ(s.friction.mu, 0.6);
  EXPECT_EQ(s.steering.kind, SteeringProfile::Kind::kPaperDlc);
  EXPECT_EQ(s.steering.start_s, 1.0);
  EXPECT_EQ(s.steering.amplitude_deg, 90.0);
  EXPECT_EQ(s.steering.period_s, 2.5);
  EXPECT_EQ(s.steering.pause_s, 1.0);
  EXPECT_EQ(s.duration_s, 9.0);
  ExpectPaperPlantFactors(s);
  ExpectCommonDefaults(s);
  // The profile docs/validation.md describes: peak at 1 + 2.5/4 s, zero pause, negated second sine.
  EXPECT_NEAR(s.steering.SteerSwDeg(1.625), 90.0, 1e-9);
  EXPECT_EQ(s.steering.SteerSwDeg(4.0), 0.0);
  EXPECT_NEAR(s.steering.SteerSwDeg(4.5 + 0.625), -90.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.steering.EndOfMotion_s(), 7.0);
}

TEST(ScenarioIoTest, JturnSlippery) {
  const Scenario s = LoadScenario(kScenarios + "jturn_slippery.json");
  EXPECT_EQ(s.name, "jturn_slippery");
  EXPECT_TRUE(Contains(s.description, "section 4.2"));
  EXPECT_NEAR(s.initial_speed_mps, 80.0 / 3.6, 1e-9);
  EXPECT_EQ(s.friction.kind, FrictionMap::Kind::kUniform);
  EXPECT_EQ(s.friction.mu, 0.4);
  EXPECT_EQ(s.steering.kind, SteeringProfile::Kind::kRamp);
  EXPECT_EQ(s.steering.start_s, 1.0);
  EXPECT_EQ(s.steering.end_s, 1.5);
  EXPECT_EQ(s.steering.amplitude_deg, 80.0);
  EXPECT_EQ(s.duration_s, 8.0);
  ExpectPaperPlantFactors(s);
  ExpectCommonDefaults(s);
  EXPECT_DOUBLE_EQ(s.steering.SteerSwDeg(1.25), 40.0);
  EXPECT_EQ(s.steering.SteerSwDeg(5.0), 80.0);
}

TEST(ScenarioIoTest, JturnIceEntry) {
  const Scenario s = LoadScenario(kScenarios + "jturn_ice_entry.json");
  EXPECT_EQ(s.name, "jturn_ice_entry");
  EXPECT_TRUE(Contains(s.description, "section 4.3"));
  EXPECT_NEAR(s.initial_speed_mps, 80.0 / 3.6, 1e-9);
  EXPECT_EQ(s.friction.kind, FrictionMap::Kind::kTimeStep);
  EXPECT_EQ(s.friction.mu, 0.9);
  EXPECT_EQ(s.friction.mu_after, 0.2);
  EXPECT_EQ(s.friction.switch_time_s, 3.0);
  EXPECT_EQ(s.friction.At(2.999, 0.0, true), 0.9);
  EXPECT_EQ(s.friction.At(3.0, 0.0, false), 0.2);
  EXPECT_EQ(s.steering.kind, SteeringProfile::Kind::kRamp);
  EXPECT_EQ(s.steering.start_s, 1.0);
  EXPECT_EQ(s.steering.end_s, 1.5);
  EXPECT_EQ(s.steering.amplitude_deg, 80.0);
  EXPECT_EQ(s.duration_s, 8.0);
  ExpectPaperPlantFactors(s);
  ExpectCommonDefaults(s);
}

TEST(ScenarioIoTest, OptionalKeysAndSplitMuZones) {
  json j = Shipped("jturn_slippery");
  j.erase("plant_factors");
  j.erase("description");
  j["friction"] = json::parse(R"({"type": "zones", "right_side_factor": 0.5, "zones": [
      {"start_x_m": 0, "friction_coefficient": 0.9}, {"start_x_m": 50, "friction_coefficient": 0.3}]})");
  j["dt_s"] = 0.0005;
  j["controller_dt_s"] = 0.002;
  j["log_dt_s"] = 0.005;
  j["score_from_s"] = 0.0;
  j["spin_beta_deg"] = 10.0;
  j["terminate_beta_deg"] = 45.0;
  j["drive_torque_Nm"] = 150.0;
  const Scenario s = ReadScenario(j, kEdited);
  EXPECT_TRUE(s.plant_factors.empty());
  EXPECT_EQ(s.description, "");
  EXPECT_EQ(s.friction.kind, FrictionMap::Kind::kZones);
  ASSERT_EQ(s.friction.zones.size(), 2u);
  EXPECT_EQ(s.friction.zones[1].start_x_m, 50.0);
  EXPECT_EQ(s.friction.At(0.0, 60.0, true), 0.3);
  EXPECT_EQ(s.friction.At(0.0, 60.0, false), 0.15);
  EXPECT_EQ(s.friction.At(0.0, -10.0, true), 0.9);
  EXPECT_EQ(s.dt_s, 0.0005);
  EXPECT_EQ(s.controller_dt_s, 0.002);
  EXPECT_EQ(s.log_dt_s, 0.005);
  EXPECT_EQ(s.score_from_s, 0.0);
  EXPECT_EQ(s.spin_beta_deg, 10.0);
  EXPECT_EQ(s.terminate_beta_deg, 45.0);
  EXPECT_EQ(s.drive_torque_Nm, 150.0);
}

TEST(ScenarioIoTest, ControllerStepDefaultsToThePlantStep) {
  json j = Shipped("jturn_slippery");
  j["dt_s"] = 0.002;
  EXPECT_EQ(ReadScenario(j, kEdited).controller_dt_s, 0.002);
}

TEST(ScenarioIoTest, EverySteeringType) {
  json j = Shipped("jturn_slippery");
  j["steering"] = json::parse(R"({"type": "step", "start_s": 0.5, "amplitude_sw_deg": -30})");
  SteeringProfile s = ReadScenario(j, kEdited).steering;
  EXPECT_EQ(s.kind, SteeringProfile::Kind::kStep);
  EXPECT_EQ(s.amplitude_deg, -30.0);
  EXPECT_EQ(s.rate_deg_per_s, 0.0);

  j["steering"] = json::parse(
      R"({"type": "sine", "start_s": 1, "amplitude_sw_deg": 45, "period_s": 2, "cycles": 3})");
  s = ReadScenario(j, kEdited).steering;
  EXPECT_EQ(s.kind, SteeringProfile::Kind::kSine);
  EXPECT_EQ(s.period_s, 2.0);
  EXPECT_EQ(s.cycles, 3.0);
  j["steering"].erase("cycles");
  EXPECT_EQ(ReadScenario(j, kEdited).steering.cycles, 1.0);

  j["steering"] =
      json::parse(R"({"type": "sine_with_dwell", "start_s": 1, "amplitude_sw_deg": 90})");
  s = ReadScenario(j, kEdited).steering;
  EXPECT_EQ(s.kind, SteeringProfile::Kind::kSineWithDwell);
  EXPECT_EQ(s.frequency_hz, 0.7);
  EXPECT_EQ(s.dwell_s, 0.5);

  j["steering"] = json::parse(R"({"type": "increasing", "start_s": 1, "rate_deg_per_s": 13.5})");
  s = ReadScenario(j, kEdited).steering;
  EXPECT_EQ(s.kind, SteeringProfile::Kind::kIncreasing);
  EXPECT_EQ(s.rate_deg_per_s, 13.5);
  EXPECT_EQ(s.amplitude_deg, 0.0);
}

TEST(ScenarioIoTest, TableSteeringReadsACsvNextToTheScenario) {
  std::string pattern = ::testing::TempDir() + "scenario_io_test_XXXXXX";
  ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
  const std::string dir = pattern;
  std::ofstream(dir + "/steer.csv") << "t_s,steer_sw_deg,note_1\n0,0,1\n1,10,\n2,-5,3\n";
  json j = Shipped("jturn_slippery");
  j["vehicle"] = kDataDir + "/vehicles/paper_sedan.json";  // absolute
  j["steering"] = json::parse(R"({"type": "table", "csv": "steer.csv"})");
  const Scenario s = ReadScenario(j, dir + "/scenario.json");
  EXPECT_EQ(s.steering.kind, SteeringProfile::Kind::kTable);
  EXPECT_EQ(s.steering.table_time_s, (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(s.steering.table_steer_deg, (std::vector<double>{0, 10, -5}));
  EXPECT_DOUBLE_EQ(s.steering.SteerSwDeg(1.5), 2.5);

  // The CSV's own errors name the CSV file and line.
  std::ofstream(dir + "/steer.csv") << "t_s,steer_sw_deg\n0,0\n1,\n";
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadScenario(j, dir + "/scenario.json"); }),
                       dir + "/steer.csv:3: column 'steer_sw_deg': empty cell"));
  std::ofstream(dir + "/steer.csv") << "t_s,steer_sw_deg\n0,0\n1,800\n";
  EXPECT_TRUE(
      Contains(ErrorOf([&] { ReadScenario(j, dir + "/scenario.json"); }),
               dir + "/steer.csv:3: column 'steer_sw_deg': expected a number in [-720, 720]"));
  std::ofstream(dir + "/steer.csv") << "time,steer_sw_deg\n0,0\n";
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadScenario(j, dir + "/scenario.json"); }),
                       dir + "/steer.csv:1: no time column 't_s'"));
  std::remove((dir + "/steer.csv").c_str());
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadScenario(j, dir + "/scenario.json"); }),
                       dir +
                           "/scenario.json: key 'steering.csv': steering table 'steer.csv' "
                           "(resolved to '" +
                           dir + "/steer.csv'"));
  ::rmdir(dir.c_str());
}

TEST(ScenarioIoTest, EmbeddedVehicleObject) {
  json j = Shipped("jturn_slippery");
  j["vehicle"] = ParseJsonFile(kDataDir + "/vehicles/paper_sedan.json");
  j["vehicle"]["params"]["mass_kg"] = 1400.0;
  EXPECT_EQ(ReadScenario(j, kEdited).vehicle.mass_kg, 1400.0);
  j["vehicle"]["params"]["mass_kg"] = "heavy";
  EXPECT_TRUE(
      Contains(ErrorReading(j), kEdited + ": key 'vehicle.params.mass_kg': expected a number"));
}

TEST(ScenarioIoTest, VehicleFileErrorsNameTheVehicleFile) {
  json j = Shipped("jturn_slippery");
  j["vehicle"] = "../vehicles/no_such_car.json";
  EXPECT_TRUE(Contains(ErrorReading(j), kEdited +
                                            ": key 'vehicle': vehicle file "
                                            "'../vehicles/no_such_car.json' (resolved to '" +
                                            kDataDir + "/vehicles/no_such_car.json'"));
  EXPECT_TRUE(Contains(ErrorReading(j), "does not exist"));
  j["vehicle"] = 3;
  EXPECT_TRUE(
      Contains(ErrorReading(j), kEdited + ": key 'vehicle': expected the path of a vehicle file"));
  // A broken vehicle file: the message starts with that file, and names the scenario too.
  const std::string car =
      ::testing::TempDir() + "scenario_io_test_car_" + std::to_string(::getpid()) + ".json";
  json vehicle = ParseJsonFile(kDataDir + "/vehicles/paper_sedan.json");
  vehicle["params"]["track_width_m"] = 30;
  std::ofstream(car) << vehicle.dump(2);
  j["vehicle"] = car;
  const std::string message = ErrorReading(j);
  std::remove(car.c_str());
  EXPECT_EQ(message.rfind(car + ": key 'params.track_width_m': expected a number in [0.5, 3] m", 0),
            0u)
      << message;
  EXPECT_TRUE(Contains(message, "vehicle of scenario " + kEdited));
}

TEST(ScenarioIoTest, UnknownKeysSuggest) {
  json j = Shipped("jturn_slippery");
  j["friction"]["frictoin_coefficient"] = j["friction"]["friction_coefficient"];
  j["friction"].erase("friction_coefficient");
  EXPECT_TRUE(Contains(ErrorReading(j), kEdited + ": unknown key 'friction.frictoin_coefficient' "
                                                  "(did you mean 'friction_coefficient'?)"));
  j = Shipped("jturn_slippery");
  j["log_dt"] = 0.01;
  EXPECT_EQ(ErrorReading(j), kEdited + ": unknown key 'log_dt' (did you mean 'log_dt_s'?)");
  j = Shipped("jturn_slippery");
  j["steering"]["amplitude_deg"] = 80;
  j["steering"].erase("amplitude_sw_deg");
  EXPECT_TRUE(Contains(ErrorReading(j),
                       "unknown key 'steering.amplitude_deg' (did you mean "
                       "'amplitude_sw_deg'?)"));
  j = Shipped("jturn_slippery");
  j["steering"]["period_s"] = 2.0;  // a sine key on a ramp
  EXPECT_TRUE(Contains(ErrorReading(j), "unknown key 'steering.period_s'"));
}

TEST(ScenarioIoTest, PlantFactorsMustNameVehicleFields) {
  json j = Shipped("jturn_slippery");
  j["plant_factors"]["yaw_inertia"] = 1.2;
  EXPECT_TRUE(Contains(ErrorReading(j), kEdited +
                                            ": unknown key 'plant_factors.yaw_inertia': not a "
                                            "vehicle field (did you mean 'yaw_inertia_kgm2'?)"));
  j = Shipped("jturn_slippery");
  j["plant_factors"]["mass_kg"] = 11;
  EXPECT_TRUE(Contains(ErrorReading(j),
                       "key 'plant_factors.mass_kg': expected a number in [0.1, 10], "
                       "got 11"));
  // Only the sprung mass grows: the plant's sprung mass exceeds its total mass.
  j = Shipped("jturn_slippery");
  j["plant_factors"]["mass_kg"] = 1.0;
  j["plant_factors"]["sprung_mass_kg"] = 1.2;
  EXPECT_TRUE(Contains(ErrorReading(j),
                       "key 'plant_factors.sprung_mass_kg': the plant's "
                       "sprung_mass_kg = 1392 kg exceeds mass_kg = 1280 kg"));
}

TEST(ScenarioIoTest, WrongTypesMissingKeysAndRanges) {
  json j = Shipped("jturn_slippery");
  j["steering"]["amplitude_sw_deg"] = "abc";
  EXPECT_EQ(ErrorReading(j), kEdited +
                                 ": key 'steering.amplitude_sw_deg': expected a number in "
                                 "[-720, 720] deg, got \"abc\"");
  j = Shipped("jturn_slippery");
  j.erase("duration_s");
  EXPECT_EQ(ErrorReading(j),
            kEdited + ": missing required key 'duration_s' (a number in [0.01, 600], s)");
  j = Shipped("jturn_slippery");
  j["initial_speed_mps"] = 0.5;
  EXPECT_TRUE(
      Contains(ErrorReading(j), "key 'initial_speed_mps': expected a number in (0.5, 80] m/s"));
  j["initial_speed_mps"] = 81;
  EXPECT_TRUE(
      Contains(ErrorReading(j), "key 'initial_speed_mps': expected a number in [0.5, 80] m/s"));
  j = Shipped("jturn_slippery");
  j["friction"]["friction_coefficient"] = 2.0;
  EXPECT_TRUE(Contains(ErrorReading(j),
                       "key 'friction.friction_coefficient': expected a number in "
                       "[0.05, 1.5], got 2"));
  j = Shipped("jturn_slippery");
  j["friction"]["type"] = "uniformly";
  EXPECT_TRUE(Contains(ErrorReading(j),
                       "key 'friction.type': expected one of \"uniform\", "
                       "\"time_step\", \"zones\", got \"uniformly\" (did you mean "
                       "\"uniform\"?)"));
  j = Shipped("jturn_slippery");
  j["steering"]["end_s"] = 1.0;
  EXPECT_TRUE(
      Contains(ErrorReading(j), "key 'steering.end_s': expected a time after start_s = 1 s"));
  j = Shipped("jturn_slippery");
  j["dt_s"] = 0.1;
  EXPECT_TRUE(Contains(ErrorReading(j), "key 'dt_s': expected a number in [1e-05, 0.01] s"));
  j = Shipped("jturn_slippery");
  j["name"] = "";
  EXPECT_TRUE(Contains(ErrorReading(j), "key 'name': expected a non-empty name"));
}

TEST(ScenarioIoTest, StepsMustBeMultiplesOfDt) {
  json j = Shipped("jturn_slippery");
  j["controller_dt_s"] = 0.0015;
  EXPECT_TRUE(Contains(ErrorReading(j), kEdited + ": key 'controller_dt_s': 0.0015 s is not an "
                                                  "integer multiple of dt_s = 0.001 s"));
  j = Shipped("jturn_slippery");
  j["dt_s"] = 0.003;
  EXPECT_TRUE(Contains(ErrorReading(j),
                       "key 'log_dt_s': the default 0.01 s is not an integer "
                       "multiple of dt_s = 0.003 s; set log_dt_s"));
  j["log_dt_s"] = 0.012;
  EXPECT_EQ(ReadScenario(j, kEdited).log_dt_s, 0.012);
  // Within 1e-9 relative: 0.003 is 3 * 0.001 although 0.003 / 0.001 = 2.9999999999999996.
  j = Shipped("jturn_slippery");
  j["controller_dt_s"] = 0.003;
  EXPECT_EQ(ReadScenario(j, kEdited).controller_dt_s, 0.003);
}

TEST(ScenarioIoTest, CrossKeyChecks) {
  json j = Shipped("jturn_slippery");
  j["score_from_s"] = 8.0;
  EXPECT_TRUE(
      Contains(ErrorReading(j), "key 'score_from_s': expected a time before duration_s = 8 s"));
  j = Shipped("jturn_slippery");
  j["spin_beta_deg"] = 30.0;
  j["terminate_beta_deg"] = 20.0;
  EXPECT_TRUE(
      Contains(ErrorReading(j), "key 'terminate_beta_deg': expected a number in [30, 180] deg"));
  j = Shipped("jturn_slippery");
  j["friction"] = json::parse(R"({"type": "zones", "zones": [
      {"start_x_m": 0, "friction_coefficient": 0.9}, {"start_x_m": 100, "friction_coefficient": 0.3},
      {"start_x_m": 100, "friction_coefficient": 0.5}]})");
  EXPECT_TRUE(Contains(ErrorReading(j), kEdited +
                                            ": key 'friction.zones[2].start_x_m': 100 m does "
                                            "not exceed the previous zone's start_x_m = 100 m"));
  j["friction"]["zones"] = json::array();
  EXPECT_TRUE(
      Contains(ErrorReading(j), "key 'friction.zones': expected an array of at least 1 object"));
  j = Shipped("jturn_slippery");
  j["steering"] = json::parse(R"({"type": "increasing", "start_s": 1, "rate_deg_per_s": 0})");
  EXPECT_TRUE(Contains(ErrorReading(j), "key 'steering.rate_deg_per_s': expected a non-zero rate"));
}

}  // namespace
}  // namespace yawlab
