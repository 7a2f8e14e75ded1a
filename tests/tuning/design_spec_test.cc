// Design specs (tuning/design_spec.h) and the standards evaluation (tuning/standards_evaluation.h):
// the loader names the key of every bad spec, the shipped spec loads, and one evaluation returns
// the spec's requirements, in order, with consistent margins.
#include "tuning/design_spec.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "model/io/errors.h"
#include "tuning/standards_evaluation.h"

namespace yawlab {
namespace {

const std::string kData = YAWLAB_DATA_DIR;

// A small valid spec; `patch` is merged over it (null values delete keys).
nlohmann::json TinySpec() {
  return nlohmann::json::parse(R"({
    "name": "tiny",
    "start_controller": ")" + std::string(YAWLAB_TEST_DIR) +
                               R"(/data/controllers/tune_test_start.json",
    "variables": [{"path": "upper_layer.k2_radps2", "min": 1.0, "max": 20.0, "log_scale": true}],
    "evaluation": {
      "scenarios": [")" + kData +
                               R"(/scenarios/jturn_slippery.json"],
      "standard_tests": {"fmvss126": {"max_amplitude_deg": 60}}
    },
    "requirements": {"fmvss126_compliant": true, "no_spin": "all", "max_wheel_lock_s": 0.3,
                     "peak_beta_rad": {"jturn_slippery": 0.2}},
    "search": {"algorithm": "GN_ISRES+LN_BOBYQA", "max_evaluations": 6, "seed": 3}
  })");
}

std::string Write(const std::string& name, const nlohmann::json& j) {
  const std::string path = testing::TempDir() + "/" + name + ".json";
  std::ofstream(path) << j.dump(2);
  return path;
}

// The InputError message of loading `j`, "" if it loads.
std::string LoadError(const std::string& name, const nlohmann::json& j) {
  try {
    LoadDesignSpec(Write(name, j), kData);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DesignSpec, TheShippedStandardsSpecLoads) {
  const DesignSpec s = LoadDesignSpec(kData + "/tune/standards.json", kData);
  EXPECT_EQ(s.variables.size(), 18u);
  EXPECT_EQ(s.scenarios.size(), 3u);
  EXPECT_EQ(s.uncertainty.corners.size(), 8u);
  EXPECT_TRUE(s.fmvss126);
  EXPECT_TRUE(s.iso7401);
  EXPECT_EQ(s.iso3888.size(), 4u);
  EXPECT_TRUE(s.requirements.fmvss126_compliant);
  EXPECT_EQ(s.requirements.no_spin.size(), 3u);
  EXPECT_EQ(s.requirements.peak_beta_rad_nominal_plant.size(), 3u);
  ASSERT_EQ(s.requirements.yaw_rate_rms_radps_nominal_plant.size(), 1u);
  EXPECT_EQ(s.requirements.yaw_rate_rms_radps_nominal_plant[0].first, "jturn_slippery");
  EXPECT_DOUBLE_EQ(s.requirements.yaw_rate_rms_radps_nominal_plant[0].second, 0.006);
  EXPECT_DOUBLE_EQ(s.requirements.iso7401_yaw_gain_floor, 0.8);
  EXPECT_TRUE(s.requirements.iso7401_gain_of_neutral_steer);
  EXPECT_TRUE(s.iso4138);
  EXPECT_DOUBLE_EQ(s.requirements.iso4138_max_ay_floor, 0.97);
  EXPECT_EQ(s.search.global_algorithm, "GN_ISRES");
  EXPECT_EQ(s.search.local_algorithm, "LN_BOBYQA");
}

// Every design problem the repository ships loads: its variables name controller keys of its start
// controller, within bounds, and its scenarios, tests and requirements agree. A spec broken by a
// renamed key would otherwise wait for a user to run it.
TEST(DesignSpec, EveryShippedSpecLoads) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(kData + "/tune")) {
    if (entry.path().extension() == ".json") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 5u);  // standards, its AFS and preview-driver variants, the two alones
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    DesignSpec s;
    ASSERT_NO_THROW(s = LoadDesignSpec(file, kData));
    EXPECT_FALSE(s.variables.empty());
    EXPECT_FALSE(s.name.empty());
  }
}

TEST(DesignSpec, TheIso3888MarginIsOneNumberOrOnePerPart) {
  nlohmann::json j = TinySpec();
  j.merge_patch(nlohmann::json::parse(R"({
    "evaluation": {"standard_tests": {"iso3888": [{"part": 1, "mu": 1}, {"part": 2, "mu": 1}]}},
    "requirements": {"iso3888_margin_kmh": 4}})"));
  DesignSpec s = LoadDesignSpec(Write("margin_one", j), kData);
  EXPECT_DOUBLE_EQ(s.requirements.Iso3888MarginKmh(1), 4.0);
  EXPECT_DOUBLE_EQ(s.requirements.Iso3888MarginKmh(2), 4.0);
  j["requirements"]["iso3888_margin_kmh"] = {{"iso3888_1", 5.0}, {"iso3888_2", -1.0}};
  s = LoadDesignSpec(Write("margin_each", j), kData);
  EXPECT_DOUBLE_EQ(s.requirements.Iso3888MarginKmh(1), 5.0);
  EXPECT_DOUBLE_EQ(s.requirements.Iso3888MarginKmh(2), -1.0);
}

TEST(DesignSpec, TheLaneChangeDriverIsTheLqPreviewDriverUnlessNamed) {
  nlohmann::json j = TinySpec();
  EXPECT_EQ(LoadDesignSpec(Write("driver_default", j), kData).iso3888_driver,
            LaneChangeDriver::kLqPreview);
  j["evaluation"]["standard_tests"]["iso3888_driver"] = "preview";
  EXPECT_EQ(LoadDesignSpec(Write("driver_preview", j), kData).iso3888_driver,
            LaneChangeDriver::kPreview);
}

TEST(DesignSpec, EveryBadSpecIsAnInputErrorNamingTheKey) {
  EXPECT_EQ(LoadError("good", TinySpec()), "");
  struct Case {
    const char* name;
    const char* patch;  // JSON merged over the tiny spec
    const char* key;
  };
  const std::vector<Case> cases = {
      {"unknown_path", R"({"variables": [{"path": "upper_layer.k9", "min": 1, "max": 2}]})",
       "variables[0].path"},
      {"inverted", R"({"variables": [{"path": "upper_layer.k1_radps", "min": 2, "max": 1}]})",
       "variables[0].max"},
      {"log_zero",
       R"({"variables": [{"path": "upper_layer.k1_radps", "min": 0, "max": 1, "log_scale": true}]})",
       "variables[0].min"},
      {"unknown_test", R"({"evaluation": {"standard_tests": {"fmvss127": {}}}})",
       "evaluation.standard_tests.fmvss127"},
      {"bad_driver", R"({"evaluation": {"standard_tests": {"iso3888_driver": "robot"}}})",
       "evaluation.standard_tests.iso3888_driver"},
      {"unknown_key", R"({"requirements": {"fmvss126_compliance": true}})",
       "requirements.fmvss126_compliance"},
      {"unknown_top", R"({"serach": {}})", "serach"},
      {"wrong_type", R"({"search": {"max_evaluations": "many"}})", "search.max_evaluations"},
      {"beta_name", R"({"requirements": {"peak_beta_rad": {"jturn_ice": 0.1}}})",
       "requirements.peak_beta_rad.jturn_ice"},
      {"spin_name", R"({"requirements": {"no_spin": ["dlc_gravel"]}})", "requirements.no_spin[0]"},
      {"needs_test", R"({"requirements": {"iso7401_yaw_gain_floor": 0.8}})",
       "requirements.iso7401_yaw_gain_floor"},
      {"needs_ramp", R"({"requirements": {"iso4138_max_ay_floor": 0.97}})",
       "requirements.iso4138_max_ay_floor"},
      {"shipped_name", R"({"requirements": {"peak_beta_rad_nominal_plant": {"jturn_ice": 0.1}}})",
       "requirements.peak_beta_rad_nominal_plant.jturn_ice"},
      {"rms_name", R"({"requirements": {"yaw_rate_rms_radps_nominal_plant": {"jturn": 0.01}}})",
       "requirements.yaw_rate_rms_radps_nominal_plant.jturn"},
      {"rms_negative",
       R"({"requirements": {"yaw_rate_rms_radps_nominal_plant": {"jturn_slippery": -0.01}}})",
       "requirements.yaw_rate_rms_radps_nominal_plant.jturn_slippery"},
      {"margin_part", R"({"evaluation": {"standard_tests": {"iso3888": [{"part": 2, "mu": 1}]}},
                          "requirements": {"iso3888_margin_kmh": {"iso3888_1": 5, "iso3888_3": 0}}})",
       "requirements.iso3888_margin_kmh.iso3888_3"},
      {"margin_missing", R"({"evaluation": {"standard_tests": {"iso3888": [{"part": 2, "mu": 1}]}},
                             "requirements": {"iso3888_margin_kmh": {"iso3888_1": 5}}})",
       "requirements.iso3888_margin_kmh.iso3888_2"},
      {"gain_of", R"({"evaluation": {"standard_tests": {"iso7401": {}}},
                      "requirements": {"iso7401_yaw_gain_floor": 0.8,
                                       "iso7401_yaw_gain_of": "neutral"}})",
       "requirements.iso7401_yaw_gain_of"},
  };
  for (const Case& c : cases) {
    nlohmann::json j = TinySpec();
    j.merge_patch(nlohmann::json::parse(c.patch));
    const std::string message = LoadError(c.name, j);
    EXPECT_NE(message.find(c.name), std::string::npos) << message;  // the spec file
    EXPECT_NE(message.find("'" + std::string(c.key) + "'"), std::string::npos)
        << c.name << ": " << message;
  }
}

// An `_as_shipped` requirement reads the corner that keeps the scenario's plant: a set without one
// is an error naming the requirement; without any set, every run is the scenario as shipped.
TEST(DesignSpec, AnAsShippedRequirementNeedsTheScenarioAsShipped) {
  nlohmann::json j = TinySpec();
  j["requirements"]["yaw_rate_rms_radps_as_shipped"] = {{"jturn_slippery", 0.01}};
  EXPECT_EQ(LoadError("shipped_none", j), "");
  j["evaluation"]["uncertainty"] = kData + "/uncertainty/paper_corners.json";
  const std::string message = LoadError("shipped_missing", j);
  EXPECT_NE(message.find("'requirements.yaw_rate_rms_radps_as_shipped'"), std::string::npos)
      << message;
  EXPECT_NE(message.find("\"plant_factors\": \"scenario\""), std::string::npos) << message;
  j["evaluation"]["uncertainty"] = kData + "/uncertainty/paper_corners_and_shipped.json";
  EXPECT_EQ(LoadError("shipped_present", j), "");
}

// The as-shipped corner's figures are those of the scenario run with no uncertainty set (its own
// plant), and differ from the nominal plant's: jturn_slippery is shipped with +10 % mass, +15 %
// yaw inertia and -15 % tires.
TEST(StandardsEvaluation, TheAsShippedRequirementsReadTheScenarioAsShipped) {
  nlohmann::json j = TinySpec();
  j["evaluation"].erase("standard_tests");
  j["requirements"] = {{"peak_beta_rad_as_shipped", {{"jturn_slippery", 0.2}}},
                       {"yaw_rate_rms_radps_as_shipped", {{"jturn_slippery", 0.05}}},
                       {"yaw_rate_rms_radps_nominal_plant", {{"jturn_slippery", 0.05}}}};
  const auto figures = [&](const std::string& name, const nlohmann::json& spec_json) {
    const DesignSpec spec = LoadDesignSpec(Write(name, spec_json), kData);
    return StandardsEvaluator(spec, 2).EvaluateFull(LoadControllerSpec(spec.start_controller));
  };
  const StandardsFigures alone = figures("shipped_alone", j);
  j["evaluation"]["uncertainty"] = kData + "/uncertainty/paper_corners_and_shipped.json";
  const StandardsFigures nine = figures("shipped_nine", j);
  const auto value = [](const StandardsFigures& f, const std::string& name) {
    for (const RequirementResult& r : f.requirements) {
      if (r.name == name) return r;
    }
    ADD_FAILURE() << "no requirement " << name;
    return RequirementResult();
  };
  for (const char* name : {"peak_beta_rad_as_shipped.jturn_slippery",
                           "yaw_rate_rms_radps_as_shipped.jturn_slippery"}) {
    EXPECT_EQ(value(nine, name).value, value(alone, name).value) << name;
    EXPECT_NE(value(nine, name).detail.find("'as_shipped'"), std::string::npos) << name;
  }
  EXPECT_NE(value(nine, "yaw_rate_rms_radps_as_shipped.jturn_slippery").value,
            value(nine, "yaw_rate_rms_radps_nominal_plant.jturn_slippery").value);
}

TEST(StandardsEvaluation, ReturnsTheSpecsRequirementsInOrderWithConsistentMargins) {
  const DesignSpec spec = LoadDesignSpec(Write("eval", TinySpec()), kData);
  StandardsEvaluator evaluator(spec, 2);
  const ControllerSpec start = LoadControllerSpec(spec.start_controller);
  const StandardsFigures f = evaluator.EvaluateFull(start);
  std::vector<std::string> names;
  for (const RequirementResult& r : f.requirements) names.push_back(r.name);
  EXPECT_EQ(names, (std::vector<std::string>{"fmvss126_compliant", "no_spin.jturn_slippery",
                                             "max_wheel_lock_s", "peak_beta_rad.jturn_slippery"}));
  EXPECT_EQ(evaluator.RequirementCount(), 4u);
  // Up to 60 deg: 1.5A, 2A, 2.5A and the final 60 deg run, both ways.
  EXPECT_EQ(f.swd.size(), 8u);
  for (const RequirementResult& r : f.requirements) {
    EXPECT_EQ(r.met, r.margin >= 0.0 && r.constraint <= 0.0) << r.name;
  }
  const RequirementResult& beta = f.requirements[3];
  EXPECT_DOUBLE_EQ(beta.margin, 0.2 - beta.value);
  EXPECT_DOUBLE_EQ(beta.constraint, (beta.value - 0.2) / 0.2);
  // The search evaluation covers the same requirements.
  evaluator.Verify(start, TunePoint());
  EXPECT_EQ(evaluator.EvaluateSearch(start).requirements.size(), 4u);
}

// The ISO 4138 floor reads the ramp's largest |ay| against the uncontrolled car's on the same
// ramp: the uncontrolled car itself scores exactly 1, and a controller whose friction-drop reserve
// caps the yaw rate at about 0.26 rad/s (4.6 m/s^2 at 80 km/h) takes the rest of the grip away.
TEST(StandardsEvaluation, TheIso4138FloorCatchesAControllerThatTakesTheSteadyGrip) {
  nlohmann::json j = TinySpec();
  j["evaluation"].erase("scenarios");
  j["evaluation"]["standard_tests"] = {{"iso4138", nlohmann::json::object()}};
  j["requirements"] = {{"iso4138_max_ay_floor", 0.97}};
  j["start_controller"] = kData + "/controllers/msmc_default.json";
  const DesignSpec spec = LoadDesignSpec(Write("ramp", j), kData);
  StandardsEvaluator evaluator(spec, 2);
  const auto ramp = [&](const ControllerSpec& c) {
    const StandardsFigures f = evaluator.EvaluateFull(c);
    EXPECT_EQ(f.requirements.size(), 1u);
    return f.requirements.empty() ? RequirementResult() : f.requirements[0];
  };
  const RequirementResult none = ramp(LoadControllerSpec("none"));
  EXPECT_EQ(none.name, "iso4138_max_ay");
  EXPECT_DOUBLE_EQ(none.value, 1.0);
  EXPECT_GT(evaluator.uncontrolled().iso4138_max_ay_mps2, 6.0);  // 2A at 80 km/h on mu 1
  EXPECT_TRUE(none.met);
  ControllerSpec capped = LoadControllerSpec(spec.start_controller);
  capped.msmc.reserve_friction = 0.2;
  capped.msmc.reserve_yaw_decel_radps2 = 0.06;  // 0.088 + sqrt(2 * 0.06 * 0.26) = 0.265 rad/s
  const RequirementResult taken = ramp(capped);
  EXPECT_LT(taken.value, 0.8);
  EXPECT_FALSE(taken.met);
  EXPECT_LT(taken.margin, 0.0);
}

TEST(StandardsEvaluation, AnotherVehicleChangesTheFigures) {
  DesignSpec spec = LoadDesignSpec(Write("vehicle", TinySpec()), kData);
  const ControllerSpec start = LoadControllerSpec(spec.start_controller);
  const double before = StandardsEvaluator(spec, 1).EvaluateFull(start).cost.total;
  VehicleParamsd heavy = spec.scenarios[0].vehicle;
  heavy.mass_kg *= 1.15;
  UseVehicle(&spec, heavy, "heavy.json");
  EXPECT_EQ(spec.base.vehicle.mass_kg, heavy.mass_kg);
  EXPECT_NE(StandardsEvaluator(spec, 1).EvaluateFull(start).cost.total, before);
}

}  // namespace
}  // namespace yawlab
