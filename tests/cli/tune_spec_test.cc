// `yawlab tune --spec` end to end on a tiny design problem (one scenario, the FMVSS 126 series up
// to 60 deg, one variable, a handful of evaluations), and `--vehicle` on tune, suite, compare and
// simulate: it takes effect, and a bad vehicle file exits 2 naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/run_yawlab.h"

namespace yawlab {
namespace {

using test::RunYawlab;
using test::Slurp;

const std::string kData = YAWLAB_DATA_DIR;

nlohmann::json TinySpec() {
  return nlohmann::json::parse(R"({
    "name": "tiny",
    "start_controller": ")" + std::string(YAWLAB_TEST_DIR) +
                               R"(/data/controllers/tune_test_start.json",
    "variables": [{"path": "upper_layer.k2_radps2", "min": 1.0, "max": 20.0, "log_scale": true},
                  {"path": "slip_controller.max_brake_slip", "min": 0.02, "max": 0.3}],
    "evaluation": {
      "scenarios": [")" + kData +
                               R"(/scenarios/jturn_slippery.json"],
      "standard_tests": {"fmvss126": {"max_amplitude_deg": 60}}
    },
    "requirements": {"fmvss126_compliant": true, "no_spin": "all", "max_wheel_lock_s": 0.3},
    "search": {"algorithm": "GN_ISRES+LN_BOBYQA", "max_evaluations": 8, "seed": 3}
  })");
}

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(TuneSpec, ATinySpecRunsEndToEndAndMeetsItsRequirements) {
  const std::string spec = Write("tiny_spec.json", TinySpec().dump(2));
  const std::string out = testing::TempDir() + "/tiny_tuned.json";
  const test::YawlabRun r = RunYawlab("tune --spec '" + spec + "' --out '" + out + "' --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("every requirement met"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("met    fmvss126_compliant"), std::string::npos) << r.out;
  const nlohmann::json tuned = nlohmann::json::parse(Slurp(out));
  const nlohmann::json& req = tuned["provenance"]["after"]["requirements"];
  ASSERT_EQ(req.size(), 3u);
  EXPECT_EQ(req[0]["name"], "fmvss126_compliant");
  EXPECT_TRUE(tuned["provenance"]["after"]["all_requirements_met"].get<bool>());
  EXPECT_LE(tuned["provenance"]["evaluations"].get<int>(), 8);
}

TEST(TuneSpec, AnInfeasibleRequirementExitsOneWritesTheBestAndNamesIt) {
  nlohmann::json j = TinySpec();
  j["requirements"]["peak_beta_rad"] = {{"jturn_slippery", 0.001}};
  const std::string spec = Write("infeasible_spec.json", j.dump(2));
  const std::string out = testing::TempDir() + "/infeasible_tuned.json";
  std::filesystem::remove(out);
  const test::YawlabRun r = RunYawlab("tune --spec '" + spec + "' --out '" + out + "' --quiet");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  ASSERT_TRUE(std::filesystem::exists(out));
  EXPECT_NE(r.out.find("FAILED peak_beta_rad.jturn_slippery"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("margin -"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("requirements not met"), std::string::npos) << r.out;
  const std::string first_line = r.out.substr(0, r.out.find('\n'));
  EXPECT_EQ(first_line.find("tune: converged after"), std::string::npos) << first_line;
  const nlohmann::json tuned = nlohmann::json::parse(Slurp(out));
  const std::string reason = tuned["provenance"]["stop_reason"];
  EXPECT_NE(reason, "converged");
  EXPECT_NE(reason.find("requirements not met"), std::string::npos) << reason;
  EXPECT_FALSE(tuned["provenance"]["after"]["all_requirements_met"].get<bool>());
}

TEST(TuneSpec, TheYawRateRmsRequirementIsTheScenariosOwnMetric) {
  // Without an uncertainty set the "nominal plant" is the scenario's own: the requirement's value
  // at the start point must be what `yawlab simulate` of the start controller reports.
  nlohmann::json j = TinySpec();
  j["requirements"] = {{"yaw_rate_rms_radps_nominal_plant", {{"jturn_slippery", 1e-4}}}};
  j["search"]["max_evaluations"] = 2;
  const std::string spec = Write("rms_spec.json", j.dump(2));
  const std::string out = testing::TempDir() + "/rms_tuned.json";
  const test::YawlabRun r = RunYawlab("tune --spec '" + spec + "' --out '" + out + "' --quiet");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;  // 1e-4 rad/s is out of reach
  EXPECT_NE(r.out.find("FAILED yaw_rate_rms_radps_nominal_plant.jturn_slippery"), std::string::npos)
      << r.out;
  const nlohmann::json tuned = nlohmann::json::parse(Slurp(out));
  const nlohmann::json& before = tuned["provenance"]["before"]["requirements"];
  ASSERT_EQ(before.size(), 1u);
  const std::string dir = testing::TempDir() + "/rms_simulate";
  const test::YawlabRun sim = RunYawlab(
      "simulate --scenario " + kData + "/scenarios/jturn_slippery.json --controller " +
      std::string(YAWLAB_TEST_DIR) + "/data/controllers/tune_test_start.json --out '" + dir + "'");
  ASSERT_EQ(sim.exit_code, 0) << sim.out << sim.err;
  const double rms =
      nlohmann::json::parse(Slurp(dir + "/metrics.json"))["metrics"]["yaw_rate_rms_error_radps"];
  EXPECT_GT(rms, 1e-4);
  EXPECT_DOUBLE_EQ(before[0]["value"].get<double>(), rms);
}

TEST(TuneSpec, AnIso3888LimitBelowTheSearchedSpeedsIsMetWithoutRunning) {
  // A margin of -100 km/h puts the limit below 0 km/h: every car meets it. It once reached the
  // lane change as a negative entry speed and ended the tune with "nlopt forced stop".
  nlohmann::json j = TinySpec();
  j["evaluation"]["standard_tests"] = {{"iso3888", {{{"part", 2}, {"mu", 1.0}}}}};
  j["requirements"] = {{"iso3888_margin_kmh", -100}};
  j["search"]["max_evaluations"] = 2;
  const std::string spec = Write("low_limit_spec.json", j.dump(2));
  const std::string out = testing::TempDir() + "/low_limit_tuned.json";
  const test::YawlabRun r = RunYawlab("tune --spec '" + spec + "' --out '" + out + "' --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("met    iso3888_2_mu1_entry_speed"), std::string::npos) << r.out;
}

TEST(TuneSpec, SameBytesWithOneThreadAndWithTwo) {
  nlohmann::json j = TinySpec();
  j["search"]["max_evaluations"] = 5;
  const std::string spec = Write("jobs_spec.json", j.dump(2));
  std::string bytes[2];
  // The file names itself and its command (--out): both runs write tuned.json in their own folder.
  for (int jobs : {1, 2}) {
    const std::string dir = testing::TempDir() + "/yawlab_spec_jobs" + std::to_string(jobs);
    std::filesystem::create_directories(dir);
    const test::YawlabRun r = RunYawlab(
        "tune --spec '" + spec + "' --out tuned.json --quiet --jobs " + std::to_string(jobs), dir);
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    bytes[jobs - 1] = Slurp(dir + "/tuned.json");
  }
  EXPECT_FALSE(bytes[0].empty());
  EXPECT_EQ(bytes[0], bytes[1]);
}

TEST(TuneSpec, BadSpecsExitTwoNamingTheKey) {
  nlohmann::json j = TinySpec();
  j["variables"][1]["path"] = "slip_controller.max_brake_slop";
  const std::string spec = Write("bad_path_spec.json", j.dump(2));
  test::YawlabRun r = RunYawlab("tune --spec '" + spec + "' --out /tmp/never_written.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("variables[1].path"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("did you mean 'slip_controller.max_brake_slip'"), std::string::npos)
      << r.err;
  j = TinySpec();
  j["evaluation"]["standard_tests"]["iso3889"] = nlohmann::json::array();
  r = RunYawlab("tune --spec '" + Write("bad_test_spec.json", j.dump(2)) + "' --out x.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("evaluation.standard_tests.iso3889"), std::string::npos) << r.err;
  r = RunYawlab("tune --spec '" + spec + "' --out x.json --weights yaw_rate_rms=2");
  EXPECT_EQ(r.exit_code, 2);
}

// A copy of the paper sedan with 15 % more mass (the sprung mass unchanged).
std::string HeavyVehicle() {
  nlohmann::json v = nlohmann::json::parse(Slurp(kData + "/vehicles/paper_sedan.json"));
  v["params"]["mass_kg"] = v["params"]["mass_kg"].get<double>() * 1.15;
  return Write("heavy_sedan.json", v.dump(2));
}

TEST(Vehicle, AHeavierVehicleChangesTheSimulatedMetrics) {
  const std::string dir = testing::TempDir() + "/vehicle_sim";
  const test::YawlabRun a = RunYawlab("simulate --out '" + dir + "_a'");
  const test::YawlabRun b =
      RunYawlab("simulate --vehicle '" + HeavyVehicle() + "' --out '" + dir + "_b'");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_NE(Slurp(dir + "_a/metrics.json"), Slurp(dir + "_b/metrics.json"));
  const std::string cmp = testing::TempDir() + "/vehicle_cmp";
  const std::string s = kData + "/scenarios/jturn_slippery.json";
  const test::YawlabRun c = RunYawlab("compare --no-plots --controllers none --scenarios '" + s +
                                      "' --out '" + cmp + "_a'");
  const test::YawlabRun d = RunYawlab("compare --no-plots --controllers none --scenarios '" + s +
                                      "' --vehicle '" + HeavyVehicle() + "' --out '" + cmp + "_b'");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  ASSERT_EQ(d.exit_code, 0) << d.err;
  EXPECT_NE(Slurp(cmp + "_a/comparison.csv"), Slurp(cmp + "_b/comparison.csv"));
}

TEST(Vehicle, ABadVehicleFileExitsTwoOnEveryVerb) {
  nlohmann::json v = nlohmann::json::parse(Slurp(kData + "/vehicles/paper_sedan.json"));
  v["params"]["mass_kg"] = "heavy";
  const std::string bad = Write("bad_vehicle.json", v.dump(2));
  const std::string spec = Write("vehicle_spec.json", TinySpec().dump(2));
  for (const std::string& args :
       {"simulate --out " + testing::TempDir() + "/bv_sim",
        "compare --no-plots --out " + testing::TempDir() + "/bv_cmp",
        "suite --no-plots --out " + testing::TempDir() + "/bv_suite",
        "tune --out " + testing::TempDir() + "/bv_tune.json",
        "tune --spec '" + spec + "' --out " + testing::TempDir() + "/bv_spec.json"}) {
    const test::YawlabRun r = RunYawlab(args + " --vehicle '" + bad + "'");
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("bad_vehicle.json"), std::string::npos) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("params.mass_kg"), std::string::npos) << args << "\n" << r.err;
  }
}

}  // namespace
}  // namespace yawlab
