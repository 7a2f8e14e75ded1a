// control/io/controller_io.h: the controller-type registry (a type registered here, outside the
// loader, loads, writes and runs as msmc and mac do, with the loader's strict checks), and a
// controller made from its file and reset from a vehicle, with no Scenario.
#include "control/io/controller_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

#include "model/io/errors.h"
#include "model/io/vehicle_io.h"
#include "sim/io/scenario_io.h"
#include "sim/simulator.h"

namespace yawlab {
namespace {

const std::string kData = YAWLAB_DATA_DIR;

// A controller type the loader has never heard of: a constant brake torque on the rear right
// wheel, from `start_s` on. Registered at namespace scope, as a new type in its own file would be.
class ConstantBrake final : public Controller {
 public:
  ConstantBrake(double torque_Nm, double start_s) : torque_Nm_(torque_Nm), start_s_(start_s) {}
  std::string Name() const override { return "constant_brake"; }
  void Reset(const VehicleParamsd& nominal) override { resets_with_mass_kg = nominal.mass_kg; }
  ActuatorCommand Step(const Measurement& m, double, ControllerDiagnostics*) override {
    ActuatorCommand c;
    if (m.t_s >= start_s_) c.brake_torque_Nm[kRr] = torque_Nm_;
    return c;
  }
  double resets_with_mass_kg = 0;

 private:
  double torque_Nm_, start_s_;
};

ControllerType ConstantBrakeType() {
  ControllerType t;
  t.read = [](JsonObjectReader& r, ControllerSpec* spec) {
    spec->settings["torque_Nm"] = r.Number("torque_Nm", 0.0, 5000.0, "N*m");
    spec->settings["start_s"] = r.NumberOr("start_s", 0.0, 0.0, 100.0, "s");
  };
  t.make = [](const ControllerSpec& spec) -> std::unique_ptr<Controller> {
    return std::make_unique<ConstantBrake>(spec.settings.at("torque_Nm").get<double>(),
                                           spec.settings.at("start_s").get<double>());
  };
  return t;
}
const ControllerTypeRegistration kConstantBrake("constant_brake", ConstantBrakeType());

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "controller_io_test_" + name;
  std::ofstream(path) << text;
  return path;
}

std::string LoadError(const std::string& path, ProvenanceRead read = ProvenanceRead::kKeep) {
  try {
    LoadControllerSpec(path, read);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ControllerRegistry, ListsTheBuiltInTypesFirstThenTheRegisteredOnes) {
  const std::vector<std::string> names = ControllerTypeNames();
  ASSERT_GE(names.size(), 3u);
  EXPECT_EQ(names[0], "msmc");
  EXPECT_EQ(names[1], "mac");
  EXPECT_NE(std::find(names.begin(), names.end(), "constant_brake"), names.end());
}

TEST(ControllerRegistry, ARegisteredTypeLoadsWritesAndRuns) {
  const std::string path =
      WriteFile("constant_brake.json",
                R"({"type": "constant_brake", "name": "rr_300", "torque_Nm": 300, "start_s": 1})");
  const ControllerSpec spec = LoadControllerSpec(path);
  EXPECT_EQ(spec.type, "constant_brake");
  EXPECT_EQ(spec.name, "rr_300");
  EXPECT_EQ(spec.settings.at("torque_Nm").get<double>(), 300.0);
  EXPECT_TRUE(NumericFields(const_cast<ControllerSpec*>(&spec)).empty());

  const nlohmann::json written = ControllerSpecToJson(spec);
  EXPECT_EQ(written.at("type"), "constant_brake");
  EXPECT_EQ(written.at("torque_Nm").get<double>(), 300.0);
  EXPECT_EQ(written.at("start_s").get<double>(), 1.0);

  // In the closed loop: the simulator resets it with the scenario's nominal vehicle, and the brake
  // it asks for reaches the rear right wheel from 1 s on (the actuator's rate limit ramps it).
  Scenario s = LoadScenario(kData + "/scenarios/jturn_slippery.json");
  s.duration_s = 2.0;
  const std::unique_ptr<Controller> controller = MakeController(spec);
  SimulationOptions options;
  options.actuator_limits = spec.limits;
  const SimulationResult r = Simulate(s, controller.get(), options);
  EXPECT_EQ(dynamic_cast<ConstantBrake&>(*controller).resets_with_mass_kg, s.vehicle.mass_kg);
  ASSERT_FALSE(r.trace.empty());
  EXPECT_EQ(r.trace.front().brake_Nm[kRr], 0.0);
  EXPECT_NEAR(r.trace.back().brake_Nm[kRr], 300.0, 1e-9);
  EXPECT_EQ(r.trace.back().brake_Nm[kFl], 0.0);
}

TEST(ControllerRegistry, ARegisteredTypeKeepsTheLoadersStrictChecks) {
  // A misspelt required key: the reader's message for a typo, naming both keys.
  EXPECT_EQ(LoadError(WriteFile("typo.json", R"({"type": "constant_brake", "torque_nm": 300})")),
            ::testing::TempDir() +
                "controller_io_test_typo.json: unknown key 'torque_nm' (did you mean "
                "'torque_Nm'?); 'torque_Nm' is required (a number in [0, 5000], N*m)");
  const std::string unknown = LoadError(WriteFile(
      "unknown_key.json", R"({"type": "constant_brake", "torque_Nm": 300, "torque_nm": 1})"));
  EXPECT_NE(unknown.find("unknown key 'torque_nm'"), std::string::npos) << unknown;
  const std::string range =
      LoadError(WriteFile("range.json", R"({"type": "constant_brake", "torque_Nm": 9000})"));
  EXPECT_NE(range.find("key 'torque_Nm'"), std::string::npos) << range;
  EXPECT_NE(range.find("9000"), std::string::npos) << range;
  // An msmc section in another type's file is an unknown key, not silently ignored.
  const std::string section = LoadError(WriteFile(
      "section.json", R"({"type": "constant_brake", "torque_Nm": 1, "upper_layer": {}})"));
  EXPECT_NE(section.find("unknown key 'upper_layer'"), std::string::npos) << section;
}

TEST(ControllerRegistry, AnUnknownTypeListsEveryRegisteredOne) {
  const std::string message = LoadError(WriteFile("nope.json", R"({"type": "constant_brak"})"));
  EXPECT_NE(message.find(R"(key 'type': expected one of "msmc", "mac")"), std::string::npos)
      << message;
  EXPECT_NE(message.find(R"("constant_brake")"), std::string::npos) << message;
  EXPECT_NE(message.find(R"((did you mean "constant_brake"?))"), std::string::npos) << message;
}

TEST(ControllerRegistry, RejectsABadRegistration) {
  EXPECT_THROW(RegisterControllerType("msmc", ConstantBrakeType()), std::invalid_argument);
  EXPECT_THROW(RegisterControllerType("constant_brake", ConstantBrakeType()),
               std::invalid_argument);
  EXPECT_THROW(RegisterControllerType("none", ConstantBrakeType()), std::invalid_argument);
  EXPECT_THROW(RegisterControllerType("", ConstantBrakeType()), std::invalid_argument);
  ControllerType no_make = ConstantBrakeType();
  no_make.make = nullptr;
  EXPECT_THROW(RegisterControllerType("no_make", no_make), std::invalid_argument);
  const std::vector<std::string> names = ControllerTypeNames();
  EXPECT_EQ(std::find(names.begin(), names.end(), "no_make"), names.end());
  ControllerSpec unregistered;
  unregistered.type = "no_make";
  EXPECT_THROW(MakeController(unregistered), std::invalid_argument);
}

// The commands of `controller` over a straight-ahead J-turn-like input: a fixed sequence of
// measurements, so that two controllers can be compared sample for sample.
std::vector<ActuatorCommand> Commands(Controller* controller) {
  std::vector<ActuatorCommand> out;
  Measurement m;
  m.vx_mps = 22.0;
  for (int i = 0; i < 2000; ++i) {
    m.t_s = i * 0.001;
    m.steer_sw_deg = std::min(90.0, 180.0 * m.t_s);
    m.delta_driver_rad = m.steer_sw_deg / 20.0 * 3.14159265358979 / 180.0;
    m.yaw_rate_radps = 0.6 * m.delta_driver_rad;
    m.ay_mps2 = m.yaw_rate_radps * m.vx_mps;
    m.omega_radps.fill(m.vx_mps / 0.3);
    ControllerDiagnostics d;
    out.push_back(controller->Step(m, 0.001, &d));
    controller->Applied(out.back());
  }
  return out;
}

TEST(ControllerReset, FromTheVehicleFileIsTheSameAsFromTheScenarioThatNamesIt) {
  const VehicleParamsd sedan = LoadVehicle(kData + "/vehicles/paper_sedan.json");
  const Scenario scenario = LoadScenario(kData + "/scenarios/jturn_slippery.json");
  for (const char* file : {"msmc_default.json", "mac_default.json"}) {
    const ControllerSpec spec = LoadControllerSpec(kData + "/controllers/" + file);
    const std::unique_ptr<Controller> from_vehicle = MakeController(spec);
    const std::unique_ptr<Controller> from_scenario = MakeController(spec);
    from_vehicle->Reset(sedan);
    from_scenario->Reset(scenario.vehicle);
    const std::vector<ActuatorCommand> a = Commands(from_vehicle.get());
    const std::vector<ActuatorCommand> b = Commands(from_scenario.get());
    double largest = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].afs_rad, b[i].afs_rad) << file << " sample " << i;
      ASSERT_EQ(a[i].brake_torque_Nm, b[i].brake_torque_Nm) << file << " sample " << i;
      largest = std::max(largest, std::abs(a[i].afs_rad));
    }
    EXPECT_GT(largest, 0.0) << file << ": the controller never acted, the comparison shows nothing";

    // The nominal vehicle is really the controller's model: another one gives other commands.
    VehicleParamsd heavier = sedan;
    heavier.mass_kg *= 1.5;
    heavier.yaw_inertia_kgm2 *= 1.5;
    const std::unique_ptr<Controller> other = MakeController(spec);
    other->Reset(heavier);
    const std::vector<ActuatorCommand> c = Commands(other.get());
    bool differs = false;
    for (size_t i = 0; i < a.size() && !differs; ++i) differs = c[i].afs_rad != a[i].afs_rad;
    EXPECT_TRUE(differs) << file;
  }
}

// A command that only runs the controller checks the provenance without keeping it; what it runs
// is the same controller, to every key written back.
TEST(ControllerProvenance, CheckedOnlyLoadsTheSameControllerWithoutTheRecord) {
  const std::string file = kData + "/controllers/msmc_default.json";
  const ControllerSpec kept = LoadControllerSpec(file);
  const ControllerSpec checked = LoadControllerSpec(file, ProvenanceRead::kCheckOnly);
  ASSERT_TRUE(kept.provenance.is_object());
  EXPECT_FALSE(kept.provenance.empty());
  EXPECT_TRUE(checked.provenance.is_null());
  nlohmann::json without = ControllerSpecToJson(kept);
  without.erase("provenance");
  EXPECT_EQ(ControllerSpecToJson(checked), without);

  const std::string not_object =
      WriteFile("provenance_array.json", R"({"type": "msmc", "provenance": [1, 2]})");
  const std::string repeated = WriteFile(
      "provenance_repeated.json", R"({"type": "msmc", "provenance": {"a": {"b": 1, "b": 2}}})");
  for (const ProvenanceRead read : {ProvenanceRead::kKeep, ProvenanceRead::kCheckOnly}) {
    const std::string not_object_message = LoadError(not_object, read);
    EXPECT_NE(not_object_message.find("key 'provenance': expected an object"), std::string::npos)
        << not_object_message;
    const std::string repeated_message = LoadError(repeated, read);
    EXPECT_NE(repeated_message.find("duplicate key 'provenance.a.b'"), std::string::npos)
        << repeated_message;
  }
}

}  // namespace
}  // namespace yawlab
