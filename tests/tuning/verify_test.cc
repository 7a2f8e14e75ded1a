// The gain-bound verifier (tuning/verify.h): verdicts and exit codes of `yawlab verify`, the model
// error on the nominal plant, Delta on corners without mass or inertia change, reproducibility.
#include "tuning/verify.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "control/io/controller_io.h"
#include "model/io/errors.h"
#include "model/io/json_reader.h"
#include "sim/io/scenario_io.h"
#include "sim/simulator.h"
#include "tests/run_yawlab.h"

namespace yawlab {
namespace {

const std::string kData = YAWLAB_DATA_DIR;

Scenario Shipped(const std::string& name) {
  return LoadScenario(kData + "/scenarios/" + name + ".json");
}

std::vector<Scenario> PaperScenarios() {
  return {Shipped("dlc_gravel"), Shipped("jturn_slippery"), Shipped("jturn_ice_entry")};
}

// The hand-set MSMC (K1 0.25 rad/s, K2 5.8 rad/s^2, K3 40 1/s): a file no tune run rewrites.
ControllerSpec Start() { return LoadControllerSpec(kData + "/controllers/msmc_start.json"); }

UncertaintySet Corners(const std::string& json) {
  const nlohmann::json doc = ParseJsonText(json, "test.json");
  const std::string path = ::testing::TempDir() + "verify_corners_" + std::to_string(::getpid()) +
                           "_" + std::to_string(std::hash<std::string>()(json)) + ".json";
  std::ofstream(path) << doc.dump();
  return LoadUncertaintySet(path);
}

const char kNominalOnly[] =
    R"({"name": "nominal_only", "corners": [{"name": "nominal", "plant_factors": {}}]})";
const char kStiffnessOnly[] = R"({"name": "stiffness", "corners": [{"name": "tire_stiffness-15%",
    "plant_factors": {"front_cornering_stiffness_N_per_rad": 0.85, "rear_cornering_stiffness_N_per_rad": 0.85, "front_longitudinal_stiffness_N": 0.85, "rear_longitudinal_stiffness_N": 0.85}}]})";

// Runs `yawlab verify ARGUMENTS`; returns its exit code, stdout then stderr in *out.
int RunVerify(const std::string& arguments, std::string* out) {
  const test::YawlabRun run = test::RunYawlab("verify " + arguments);
  *out = run.out + run.err;
  return run.exit_code;
}

// A copy of msmc_start.json with the three gains replaced, written to a temporary file.
std::string ControllerWithGains(double k1, double k2, double k3, const std::string& tag) {
  nlohmann::json j = ParseJsonFile(kData + "/controllers/msmc_start.json");
  j["name"] = "verify_test_" + tag;
  j["upper_layer"]["k1_radps"] = k1;
  j["upper_layer"]["k2_radps2"] = k2;
  j["slip_controller"]["k3_per_s"] = k3;
  const std::string path = ::testing::TempDir() + "verify_controller_" + tag + "_" +
                           std::to_string(::getpid()) + ".json";
  std::ofstream(path) << j.dump(2);
  return path;
}

TEST(VerifyBinary, GainsFarTooSmallFailWithExitCode1) {
  const std::string file = ControllerWithGains(0.001, 0.01, 0.01, "tiny");
  std::string out;
  EXPECT_EQ(RunVerify("--controller " + file + " --samples 300", &out), 1) << out;
  EXPECT_NE(out.find("S1 sideslip"), std::string::npos) << out;
  EXPECT_NE(out.find("verdict: FAIL (S1, S2, S3)"), std::string::npos) << out;
  EXPECT_NE(out.find("estimates of a supremum"), std::string::npos) << out;
  EXPECT_NE(out.find("band of width ~phi"), std::string::npos) << out;
  std::remove(file.c_str());
}

TEST(VerifyBinary, HugeGainsPassWithExitCode0AndTheJsonSaysTheSame) {
  const std::string file = ControllerWithGains(50.0, 500.0, 5000.0, "huge");
  const std::string json =
      ::testing::TempDir() + "verify_report_" + std::to_string(::getpid()) + ".json";
  std::string out;
  EXPECT_EQ(RunVerify("--controller " + file + " --samples 300 --out " + json, &out), 0) << out;
  EXPECT_NE(out.find("verdict: PASS"), std::string::npos) << out;
  const nlohmann::json report = ParseJsonFile(json);
  EXPECT_TRUE(report.at("pass").get<bool>());
  ASSERT_EQ(report.at("surfaces").size(), 3u);
  for (const nlohmann::json& s : report.at("surfaces")) {
    EXPECT_TRUE(s.at("pass").get<bool>()) << s.dump();
    EXPECT_LT(s.at("k_min").get<double>(), s.at("k_configured").get<double>());
    EXPECT_GT(s.at("points").get<long>(), 0);
  }
  EXPECT_EQ(report.at("runs").size(), 24u);  // 3 scenarios x 8 corners
  std::remove(file.c_str());
  std::remove(json.c_str());
}

TEST(VerifyBinary, BadInputIsExitCode2) {
  std::string out;
  EXPECT_EQ(RunVerify("", &out), 2) << out;  // --controller is required
  EXPECT_EQ(RunVerify("--controller " + kData + "/controllers/mac_default.json", &out), 2) << out;
  EXPECT_NE(out.find("MSMC"), std::string::npos) << out;
  EXPECT_EQ(RunVerify("--controller " + kData + "/controllers/msmc_start.json --samples x", &out),
            2)
      << out;
  EXPECT_EQ(RunVerify("--controller " + kData + "/controllers/msmc_start.json --margin 0.7", &out),
            2)
      << out;
  EXPECT_EQ(RunVerify("--controller /nonexistent/c.json", &out), 2) << out;
  EXPECT_EQ(
      RunVerify("--controller " + kData + "/controllers/msmc_start.json --samples 10 --out " +
                    kData + "/controllers/msmc_start.json/r.json",
                &out),
      2)
      << out;
  // ... and said before the bounds are computed: nothing of the report was printed.
  EXPECT_NE(out.find("exists and is not a directory"), std::string::npos) << out;
  EXPECT_EQ(out.find("verdict"), std::string::npos) << out;
  EXPECT_EQ(
      RunVerify("--controller " + kData + "/controllers/msmc_start.json --frobnicate 1", &out), 2)
      << out;
}

// Gains of order 0.1 rad/s and 1 rad/s^2 already saturate the actuators. Against the
// paper's corners (Dugoff vs the parabola, -15 % stiffness, mu - 0.1, tire lag, the AFS beyond its
// nominal force) they are well below what the sliding conditions ask: both upper surfaces fail.
TEST(Verify, GainsThatWorkInPracticeFailTheUpperConditionsOnThePaperCorners) {
  ControllerSpec spec = Start();
  spec.msmc.k1_radps = 0.1;
  spec.msmc.k2_radps2 = 1.0;
  VerifyOptions o;
  o.samples = 500;
  const VerifyReport r = VerifyGains(
      spec, PaperScenarios(), LoadUncertaintySet(kData + "/uncertainty/paper_corners.json"), o);
  EXPECT_FALSE(r.pass);
  EXPECT_FALSE(r.surfaces[0].pass);
  EXPECT_FALSE(r.surfaces[1].pass);
  EXPECT_GT(r.surfaces[0].k_min, 1.5 * spec.msmc.k1_radps);
  EXPECT_GT(r.surfaces[1].k_min, 1.5 * spec.msmc.k2_radps2);
  EXPECT_GT(r.surfaces[0].violated_points, 0);
  EXPECT_NE(VerifyReportText(r).find("verdict: FAIL (S1, S2"), std::string::npos);
}

TEST(Verify, RejectsAControllerThatIsNotAnMsmc) {
  const ControllerSpec mac = LoadControllerSpec(kData + "/controllers/mac_default.json");
  EXPECT_THROW(VerifyGains(mac, PaperScenarios(), NominalOnly()), InputError);
}

// Near zero slip the parabola of eq. 28 and Dugoff share the slope C_alpha, so on the nominal
// plant with the true beta the sideslip row's model error is only the tire curves' shape: second
// order in the slip angles (halving the envelope quarters it). A -15 % stiffness plant is off to
// first order (halving halves it).
VerifyReport SmallEnvelope(std::vector<Scenario> scenarios, const char* corners, double scale) {
  VerifyOptions o;
  o.trajectories = false;
  o.samples = 400;
  o.braked_sample_share = 0.0;
  o.fhat_beta = FhatBeta::kTruth;
  o.envelope.max_beta_rad = scale;
  o.envelope.max_steer_rad = scale;
  o.envelope.yaw_rate_fraction = 10.0 * scale;  // a*r/vx of the order of scale
  return VerifyGains(Start(), scenarios, Corners(corners), o);
}

TEST(Verify, NominalPlantWithTrueBetaHasOnlyASecondOrderSideslipModelError) {
  const auto lf1 = [](const char* corners, double scale) {
    return SmallEnvelope(PaperScenarios(), corners, scale).surfaces[0].l_f;
  };
  const double nominal_2 = lf1(kNominalOnly, 0.002), nominal_1 = lf1(kNominalOnly, 0.001);
  const double stiff_2 = lf1(kStiffnessOnly, 0.002), stiff_1 = lf1(kStiffnessOnly, 0.001);
  EXPECT_GT(nominal_2 / nominal_1, 3.5);  // 4 for a pure second-order error
  EXPECT_LT(nominal_2 / nominal_1, 4.5);
  EXPECT_GT(stiff_2 / stiff_1, 1.7);  // 2 for first order
  EXPECT_LT(stiff_2 / stiff_1, 2.3);
  EXPECT_LT(nominal_1, 5e-4);  // rad/s, at slip angles of ~3 mrad
  EXPECT_GT(stiff_1, 5.0 * nominal_1);
}

// The yaw row is first order even on the nominal plant: roll steer (eqs. 10-11), which the
// nominal bicycle model leaves out. Without it, it is second order too.
TEST(Verify, NominalPlantYawModelErrorNearZeroSlipIsTheRollSteer) {
  std::vector<Scenario> no_roll_steer = PaperScenarios();
  for (Scenario& s : no_roll_steer) {
    s.vehicle.front_roll_steer_rad_per_rad = 0.0;
    s.vehicle.rear_roll_steer_rad_per_rad = 0.0;
  }
  const auto lf2 = [](const std::vector<Scenario>& s, double scale) {
    return SmallEnvelope(s, kNominalOnly, scale).surfaces[1].l_f;
  };
  const double with_2 = lf2(PaperScenarios(), 0.002), with_1 = lf2(PaperScenarios(), 0.001);
  const double without_2 = lf2(no_roll_steer, 0.002), without_1 = lf2(no_roll_steer, 0.001);
  EXPECT_LT(with_2 / with_1, 2.5);
  EXPECT_GT(without_2 / without_1, 3.0);
  EXPECT_LT(without_1, 0.2 * with_1);
}

// The whole envelope, no braking: on the nominal plant with the true beta what remains is the tire
// model (Dugoff per wheel with load transfer and roll steer vs the axle parabola); the -15 %
// stiffness plant adds to it. The samples are the same states on every corner, so the maxima
// over a set of corners are the maxima of its corners.
TEST(Verify, MaximaOverCornersAreTheMaximaOfTheCorners) {
  VerifyOptions o;
  o.trajectories = false;
  o.samples = 1500;
  o.fhat_beta = FhatBeta::kTruth;
  const VerifyReport nominal = VerifyGains(Start(), PaperScenarios(), Corners(kNominalOnly), o);
  const VerifyReport stiff = VerifyGains(Start(), PaperScenarios(), Corners(kStiffnessOnly), o);
  const VerifyReport both = VerifyGains(Start(), PaperScenarios(), Corners(R"({"name": "both",
      "corners": [{"name": "nominal", "plant_factors": {}},
                  {"name": "tire_stiffness-15%", "plant_factors": {
                      "front_cornering_stiffness_N_per_rad": 0.85, "rear_cornering_stiffness_N_per_rad": 0.85, "front_longitudinal_stiffness_N": 0.85, "rear_longitudinal_stiffness_N": 0.85}}]})"),
                                        o);
  EXPECT_LT(nominal.surfaces[0].l_f, stiff.surfaces[0].l_f);
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(both.surfaces[j].l_f, std::max(nominal.surfaces[j].l_f, stiff.surfaces[j].l_f));
    EXPECT_EQ(both.surfaces[j].k_min, std::max(nominal.surfaces[j].k_min, stiff.surfaces[j].k_min));
    EXPECT_EQ(both.surfaces[j].points, nominal.surfaces[j].points + stiff.surfaces[j].points);
  }
}

TEST(Verify, DeltaIsExactlyZeroWhenTheCornerKeepsMassAndInertia) {
  const UncertaintySet set = Corners(R"({"name": "no_mass", "corners": [
      {"name": "nominal", "plant_factors": {}},
      {"name": "tire_stiffness-15%", "plant_factors": {"front_cornering_stiffness_N_per_rad": 0.85,
                                                        "rear_cornering_stiffness_N_per_rad": 0.85,
                                                        "front_longitudinal_stiffness_N": 0.85,
                                                        "rear_longitudinal_stiffness_N": 0.85}},
      {"name": "nominal_mu-0.1", "plant_factors": {}, "friction_offset": -0.1}]})");
  VerifyOptions o;
  o.samples = 200;
  const VerifyReport r = VerifyGains(Start(), {Shipped("jturn_slippery")}, set, o);
  ASSERT_GT(r.trajectory_points, 1000);
  for (int j = 0; j < 2; ++j) {
    for (int k = 0; k < 2; ++k) EXPECT_EQ(r.delta_max[j][k], 0.0) << j << k;
    EXPECT_EQ(r.surfaces[j].d, 0.0);
  }
  // With them, the closed form: m_hat/m - 1 and Izz_hat/Izz - 1.
  const UncertaintySet heavy = Corners(R"({"name": "heavy", "corners": [
      {"name": "mass+10%", "plant_factors": {"mass_kg": 1.1, "sprung_mass_kg": 1.1}},
      {"name": "yaw_inertia+15%", "plant_factors": {"yaw_inertia_kgm2": 1.15}}]})");
  const VerifyReport h = VerifyGains(Start(), {Shipped("jturn_slippery")}, heavy, o);
  EXPECT_NEAR(h.delta_max[0][0], 1.0 - 1.0 / 1.1, 1e-12);
  EXPECT_NEAR(h.delta_max[1][1], 1.0 - 1.0 / 1.15, 1e-12);
  EXPECT_EQ(h.delta_max[0][1], 0.0);
  EXPECT_EQ(h.delta_max[1][0], 0.0);  // the corners keep the CG
}

TEST(Verify, SampledWorstCaseIsReproducibleWithASeed) {
  VerifyOptions o;
  o.trajectories = false;
  o.samples = 500;
  o.seed = 7;
  const UncertaintySet set = LoadUncertaintySet(kData + "/uncertainty/paper_corners.json");
  const VerifyReport a = VerifyGains(Start(), PaperScenarios(), set, o);
  const VerifyReport b = VerifyGains(Start(), PaperScenarios(), set, o);
  o.seed = 8;
  const VerifyReport c = VerifyGains(Start(), PaperScenarios(), set, o);
  for (int j = 0; j < 3; ++j) {
    const VerifyPoint& pa = a.surfaces[j].k_min_at;
    const VerifyPoint& pb = b.surfaces[j].k_min_at;
    EXPECT_EQ(a.surfaces[j].k_min, b.surfaces[j].k_min);
    EXPECT_EQ(a.surfaces[j].l_f, b.surfaces[j].l_f);
    EXPECT_EQ(pa.sample_index, pb.sample_index);
    EXPECT_EQ(pa.corner, pb.corner);
    EXPECT_EQ(pa.vx_mps, pb.vx_mps);
    EXPECT_EQ(pa.beta_rad, pb.beta_rad);
    EXPECT_EQ(pa.yaw_rate_radps, pb.yaw_rate_radps);
    EXPECT_EQ(pa.wheel, pb.wheel);
    EXPECT_NE(a.surfaces[j].k_min_at.vx_mps, c.surfaces[j].k_min_at.vx_mps);  // another seed
  }
  nlohmann::json ja = VerifyReportToJson(a), jb = VerifyReportToJson(b);
  EXPECT_EQ(ja.dump(), jb.dump());
}

TEST(Verify, BoundsAreConsistent) {
  VerifyOptions o;
  o.samples = 500;
  const UncertaintySet set = LoadUncertaintySet(kData + "/uncertainty/paper_corners.json");
  const VerifyReport r = VerifyGains(Start(), PaperScenarios(), set, o);
  for (const SurfaceBound& s : r.surfaces) {
    // Delta_jj <= 0 on the paper's corners (heavier plant), so each state needs at least
    // |f - f_hat| / (1 - margin); the separate maxima can only be more conservative.
    EXPECT_GE(s.k_min, s.l_f / (1.0 - o.margin) * (1.0 - 1e-12)) << s.name;
    EXPECT_GE(s.k_min_box, s.k_min * (1.0 - 1e-12)) << s.name;
    EXPECT_GE(s.k_min, s.k_min_no_eta) << s.name;
    EXPECT_EQ(s.k_min, std::max(s.k_min_trajectories, s.k_min_samples)) << s.name;
    EXPECT_EQ(s.pass, s.k_configured >= s.k_min) << s.name;
    EXPECT_GT(s.points, 1000) << s.name;
  }
  EXPECT_EQ(r.runs.size(), 24u);
}

TEST(Verify, GainBoundsNameTheControllerFieldsTuneCanMove) {
  VerifyOptions o;
  o.trajectories = false;
  o.samples = 100;
  ControllerSpec spec = Start();
  const VerifyReport r = VerifyGains(spec, PaperScenarios(), NominalOnly(), o);
  const auto bounds = GainBounds(r);
  ASSERT_EQ(bounds.size(), 3u);
  std::set<std::string> paths;
  for (const SpecField& f : NumericFields(&spec)) paths.insert(f.path);
  for (size_t j = 0; j < bounds.size(); ++j) {
    EXPECT_EQ(paths.count(bounds[j].first), 1u) << bounds[j].first;
    EXPECT_EQ(bounds[j].second, r.surfaces[j].k_min);
  }
  const auto function = GainBoundsFunction(PaperScenarios(), NominalOnly(), o);
  EXPECT_EQ(function(spec), bounds);
}

// The trajectories run the real closed loop: the driver hook that exposes the plant state only
// holds the steering over each 1 ms step, so the runs match the plain simulator closely.
TEST(Verify, TrajectoriesAreTheSimulatorsClosedLoop) {
  const Scenario s = Shipped("jturn_slippery");
  const ControllerSpec spec = Start();
  SimulationOptions so;
  so.record_trace = false;
  so.actuator_limits = spec.limits;
  const auto controller = MakeController(spec);
  const SimulationResult plain = Simulate(s, controller.get(), so);
  VerifyOptions o;
  o.samples = 0;
  const VerifyReport r = VerifyGains(spec, {s}, NominalOnly(), o);
  ASSERT_EQ(r.runs.size(), 1u);
  EXPECT_NEAR(r.runs[0].peak_beta_rad, plain.metrics.peak_abs_beta_rad,
              1e-3 * plain.metrics.peak_abs_beta_rad);
  EXPECT_EQ(r.runs[0].status, RunStatusName(plain.status));
}

}  // namespace
}  // namespace yawlab
