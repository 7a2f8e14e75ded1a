// The model fit (tuning/fit.h): recovery of known parameters from synthetic noisy traces made by
// yawlab itself, the cost functions' derivatives against ceres::GradientChecker, the
// rank-deficiency warning, the fitted file's round trip, input errors and the command line.
//
// The shipped traces in data/traces/ are made by ShippedTraceSpecs() below; FitShippedTraces
// checks that they still match the model and rewrites them with
//   YAWLAB_WRITE_TRACES=1 build/tests/tuning_fit_test --gtest_filter='FitShippedTraces.*'
#include "tuning/fit.h"

#include <ceres/ceres.h>
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <tuple>

#include "model/io/atomic_file.h"
#include "model/io/json_reader.h"
#include "model/io/vehicle_io.h"
#include "tests/run_yawlab.h"
#include "tests/test_support.h"
#include "tests/tuning/fit_truth_scenario.h"

namespace yawlab {
namespace {

const std::string kDataDir = YAWLAB_DATA_DIR;
const std::string kTraceDir = kDataDir + "/traces";
const std::vector<std::string> kAcceptanceFree = {"cornering_stiffness_N_per_rad",
                                                  "friction_coefficient", "yaw_inertia_kgm2"};

VehicleParamsd PaperSedan() { return LoadVehicle(kDataDir + "/vehicles/paper_sedan.json"); }

// ---------------------------------------------------------------------------------------------
// The shipped synthetic traces: what they are made of.

struct ShippedTrace {
  std::string name;
  std::string description;
  SyntheticTraceSpec spec;
  double amplitude_sw_deg, f0_hz, f1_hz, start_s, end_s;
};

// The "true" car (fit_truth_scenario.h) on mu = 0.8.
Scenario ChirpScenario(double amplitude_sw_deg, double f0_hz, double f1_hz) {
  return test::FitTruthScenario("chirp", 20.0, 0.8, 8.0,
                                ChirpSteering(amplitude_sw_deg, f0_hz, f1_hz, 0.5, 8.0, 0.01));
}

std::vector<ShippedTrace> ShippedTraceSpecs() {
  std::vector<ShippedTrace> out;
  for (const auto& [name, amplitude, description] :
       std::vector<std::tuple<std::string, double, std::string>>{
           {"chirp_20mps_limit", 65.0,
            "8 s chirp steer at 20 m/s near the limit (ay up to about 6 m/s^2 on mu = 0.8)"},
           {"chirp_20mps_linear", 15.0,
            "8 s chirp steer at 20 m/s in the linear range (ay up to about 2 m/s^2 on mu = 0.8: "
            "the "
            "tires never reach the friction limit)"}}) {
    ShippedTrace t;
    t.name = name;
    t.description = description;
    t.amplitude_sw_deg = amplitude;
    t.f0_hz = 0.2;
    t.f1_hz = 2.0;
    t.start_s = 0.5;
    t.end_s = 8.0;
    t.spec.scenario = ChirpScenario(amplitude, t.f0_hz, t.f1_hz);
    t.spec.scenario.name = name;
    t.spec.columns = {"steer_sw_deg", "vx_mps", "yaw_rate_radps", "ay_mps2"};
    t.spec.noise = {{"yaw_rate_radps", 0.004}, {"ay_mps2", 0.05}};
    t.spec.seed = name == "chirp_20mps_limit" ? 20 : 21;
    out.push_back(t);
  }
  return out;
}

std::string TruthJson(const ShippedTrace& t) {
  nlohmann::json j;
  j["trace"] = t.name + ".csv";
  j["description"] = t.description;
  j["generator"] =
      "tests/tuning/fit_test.cc ShippedTraceSpecs(); rewrite with YAWLAB_WRITE_TRACES=1 "
      "build/tests/tuning_fit_test --gtest_filter='FitShippedTraces.*'";
  const Scenario& s = t.spec.scenario;
  j["vehicle"] = nlohmann::json::parse(
      VehicleToJson(s.Plant(), t.name + "_truth",
                    "the car that made " + t.name +
                        ".csv: data/vehicles/paper_sedan.json with the plant_factors"));
  j["plant_factors"] = s.plant_factors;
  j["friction_coefficient"] = s.friction.mu;
  j["initial_speed_mps"] = s.initial_speed_mps;
  j["steering"] = {{"type", "linear chirp, steering-wheel table at 10 ms"},
                   {"amplitude_sw_deg", t.amplitude_sw_deg},
                   {"f0_hz", t.f0_hz},
                   {"f1_hz", t.f1_hz},
                   {"start_s", t.start_s},
                   {"end_s", t.end_s}};
  j["simulation"] = {{"dt_s", s.dt_s},
                     {"log_dt_s", s.log_dt_s},
                     {"drive_torque_Nm", 0.0},
                     {"integrator", "RK4, yawlab Simulate (open loop)"}};
  j["noise"] = t.spec.noise;
  j["seed"] = t.spec.seed;
  return j.dump(2) + "\n";
}

struct Truth {
  VehicleParamsd vehicle;
  double mu;
};

Truth LoadTruth(const std::string& name) {
  const std::string path = kTraceDir + "/" + name + ".truth.json";
  const nlohmann::json j = ParseJsonFile(path);
  return {ReadVehicle(j.at("vehicle"), path, "vehicle"),
          j.at("friction_coefficient").get<double>()};
}

double TrueValue(const Truth& truth, const std::string& name) {
  if (name == kFrictionName) return truth.mu;
  std::string field_name = name;  // a shorthand frees both axles, equal in every truth here
  for (const FieldShorthand& s : kFieldShorthands) {
    if (name == s.name) field_name = s.front;
  }
  double value = NAN;
  truth.vehicle.Visit([&](const char* field, const double& v, const FieldInfo&) {
    if (field_name == field) value = v;
  });
  return value;
}

FitTrace Shipped(const std::string& name) { return LoadFitTrace(kTraceDir + "/" + name + ".csv"); }

// Rows [first, last] of a trace.
FitTrace Window(const FitTrace& f, int first, int last) {
  const auto cut = [&](const std::vector<double>& v) {
    return v.empty() ? v : std::vector<double>(v.begin() + first, v.begin() + last + 1);
  };
  FitTrace w = f;
  w.t_s = cut(f.t_s);
  w.steer = cut(f.steer);
  w.vx_mps = cut(f.vx_mps);
  w.vy_mps = cut(f.vy_mps);
  w.mu = cut(f.mu);
  for (auto& b : w.brake_Nm) b = cut(b);
  for (int c = 0; c < kNumFitChannels; ++c) w.measured[c] = cut(f.measured[c]);
  return w;
}

void ExpectRecovered(const FitResult& r, const Truth& truth, double max_error) {
  for (const FitParameterReport& p : r.parameters) {
    const double true_value = TrueValue(truth, p.name);
    const double error = p.estimate - true_value;
    EXPECT_LT(std::abs(error), max_error * std::abs(true_value))
        << p.name << ": estimate " << p.estimate << ", truth " << true_value;
    ASSERT_TRUE(std::isfinite(p.std_dev)) << p.name;
    EXPECT_GT(p.std_dev, 0.0) << p.name;
    EXPECT_LT(std::abs(error), 3.0 * p.std_dev)
        << p.name << ": estimate " << p.estimate << " +- " << p.std_dev << ", truth " << true_value;
  }
}

// A brake torque profile (a test controller): from 1.5 s all four brakes ramp to 450 N*m front,
// 250 N*m rear over one second and hold. Makes torque-mode traces.
class BrakeProfile final : public Controller {
 public:
  std::string Name() const override { return "brake_profile"; }
  void Reset(const VehicleParamsd&) override {}
  ActuatorCommand Step(const Measurement& m, double, ControllerDiagnostics*) override {
    ActuatorCommand c;
    const double f = std::clamp(m.t_s - 1.5, 0.0, 1.0);
    c.brake_torque_Nm = {450.0 * f, 450.0 * f, 250.0 * f, 250.0 * f};
    return c;
  }
};

// A 4 s braking-in-a-turn trace with wheel speeds and brake torques; the truth has cornering
// stiffness x0.9 and longitudinal stiffness x0.8.
FitTrace BrakingTrace(Truth* truth) {
  BrakeProfile brakes;
  SyntheticTraceSpec spec;
  spec.scenario = ChirpScenario(0, 0, 0);
  spec.scenario.name = "braking_in_turn";
  spec.scenario.duration_s = 4.0;
  spec.scenario.plant_factors = {{"cornering_stiffness_N_per_rad", 0.9},
                                 {"longitudinal_stiffness_N", 0.8}};
  spec.scenario.steering = SteeringProfile();
  spec.scenario.steering.kind = SteeringProfile::Kind::kTable;
  spec.scenario.steering.table_time_s = {0.0, 0.5, 1.2, 4.0};
  spec.scenario.steering.table_steer_deg = {0.0, 0.0, 30.0, 30.0};
  spec.controller = &brakes;
  spec.columns = {"steer_sw_deg",   "vx_mps",         "yaw_rate_radps", "ay_mps2",
                  "omega_fl_radps", "omega_fr_radps", "omega_rl_radps", "omega_rr_radps",
                  "brake_fl_Nm",    "brake_fr_Nm",    "brake_rl_Nm",    "brake_rr_Nm"};
  spec.noise = {{"yaw_rate_radps", 0.004}, {"ay_mps2", 0.05},        {"vx_mps", 0.02},
                {"omega_fl_radps", 0.05},  {"omega_fr_radps", 0.05}, {"omega_rl_radps", 0.05},
                {"omega_rr_radps", 0.05}};
  spec.seed = 7;
  CsvTable table = MakeSyntheticTrace(spec);
  table.file = "braking_in_turn";
  truth->vehicle = spec.scenario.Plant();
  truth->mu = spec.scenario.friction.mu;
  return FitTraceFromTable(table);
}

// ---------------------------------------------------------------------------------------------

TEST(FitShippedTraces, MatchTheGeneratorAndStayUnderOneMegabyte) {
  const bool write = std::getenv("YAWLAB_WRITE_TRACES") != nullptr;
  for (const ShippedTrace& t : ShippedTraceSpecs()) {
    const CsvTable made = MakeSyntheticTrace(t.spec);
    const std::string csv = kTraceDir + "/" + t.name + ".csv";
    if (write) {
      WriteFileAtomic(csv, CsvTableText(made));
      WriteFileAtomic(kTraceDir + "/" + t.name + ".truth.json", TruthJson(t));
    }
    const CsvTable shipped = ReadCsv(csv);
    ASSERT_EQ(shipped.columns, made.columns) << csv;
    ASSERT_EQ(shipped.rows.size(), made.rows.size()) << csv;
    for (size_t k = 0; k < made.rows.size(); ++k) {
      for (size_t j = 0; j < made.columns.size(); ++j) {
        // %.9g in the file; a model change shows up far above this.
        ASSERT_NEAR(shipped.rows[k][j], made.rows[k][j], 1e-8 * (1.0 + std::abs(made.rows[k][j])))
            << csv << " row " << k << " column " << made.columns[j]
            << ": the model changed; rewrite the shipped traces (see the top of this file)";
      }
    }
    EXPECT_LT(std::filesystem::file_size(csv), 1000000u);
    const Truth truth = LoadTruth(t.name);
    EXPECT_EQ(truth.mu, t.spec.scenario.friction.mu);
    EXPECT_NEAR(truth.vehicle.yaw_inertia_kgm2, 2750.0, 1e-9);
  }
}

// The acceptance fit (docs/fit.md): cornering stiffness, friction and yaw inertia from the shipped
// near-limit chirp, starting from Table 1. Measured: 36028 +- 65 N/rad (truth 36000), 0.80021 +-
// 0.00071 (0.8), 2750.5 +- 3.2 kg*m^2 (2750).
TEST(Fit, RecoversStiffnessFrictionAndYawInertiaFromTheNearLimitChirp) {
  FitOptions options;
  options.free = kAcceptanceFree;
  const FitResult r = FitVehicle({Shipped("chirp_20mps_limit")}, PaperSedan(), options);
  EXPECT_TRUE(r.ok);
  EXPECT_TRUE(r.solved);
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_FALSE(r.rank_deficient);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  ExpectRecovered(r, LoadTruth("chirp_20mps_limit"), 0.05);
  // The estimated noise levels are the generator's (0.004 rad/s, 0.05 m/s^2) within 10 %, and the
  // fitted model leaves residuals at the noise level: RMS within 10 % of sigma.
  ASSERT_EQ(r.channels.size(), 2u);
  for (const FitChannelReport& c : r.channels) {
    const double sigma = c.channel == FitChannel::kYawRate ? 0.004 : 0.05;
    EXPECT_NEAR(c.sigma, sigma, 0.1 * sigma) << FitChannelColumn(c.channel);
    EXPECT_NEAR(c.after.rms, sigma, 0.1 * sigma) << FitChannelColumn(c.channel);
    EXPECT_GT(c.before.rms, 5.0 * c.after.rms) << FitChannelColumn(c.channel);
    EXPECT_GT(c.after.r2, 0.999) << FitChannelColumn(c.channel);
  }
  EXPECT_NEAR(r.reduced_chi_square, 1.0, 0.1);
  ASSERT_EQ(r.correlation.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(r.correlation[i][i], 1.0);
    for (int j = 0; j < 3; ++j) EXPECT_LE(std::abs(r.correlation[i][j]), 1.0 + 1e-12);
  }
}

// Model validation (no free parameters): the true car reproduces its own trace to the noise.
// A stop request (Ctrl-C in the command) ends the solve after that iteration with the best iterate
// so far: cheaper than the start, not the converged answer, marked and warned about.
TEST(Fit, AStopRequestKeepsTheBestIterateSoFar) {
  FitOptions options;
  options.free = kAcceptanceFree;
  int asked = 0;
  options.stop_requested = [&](int iterations) {
    ++asked;
    return iterations >= 2;
  };
  const FitResult r = FitVehicle({Shipped("chirp_20mps_limit")}, PaperSedan(), options);
  EXPECT_TRUE(r.ok);
  EXPECT_TRUE(r.solved);
  EXPECT_TRUE(r.interrupted);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_EQ(asked, 3);  // after iterations 0 (the start), 1 and 2
  EXPECT_LT(r.final_cost, 0.5 * r.initial_cost);
  ASSERT_EQ(r.parameters.size(), 3u);
  for (const FitParameterReport& p : r.parameters) EXPECT_NE(p.estimate, p.start) << p.name;
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_TRUE(test::Contains(r.warnings.front(), "interrupted after 2 iterations"));
  EXPECT_EQ(FitResultJson(r)["interrupted"], true);

  const FitResult full = FitVehicle({Shipped("chirp_20mps_limit")}, PaperSedan(), [] {
    FitOptions o;
    o.free = kAcceptanceFree;
    return o;
  }());
  EXPECT_GT(full.iterations, r.iterations);
  EXPECT_FALSE(full.interrupted);
}

TEST(Fit, WithNoFreeParametersValidatesTheModel) {
  const Truth truth = LoadTruth("chirp_20mps_limit");
  FitOptions options;
  options.friction_coefficient = truth.mu;
  const FitResult r = FitVehicle({Shipped("chirp_20mps_limit")}, truth.vehicle, options);
  EXPECT_TRUE(r.ok);
  EXPECT_FALSE(r.solved);
  EXPECT_TRUE(r.parameters.empty());
  ASSERT_EQ(r.channels.size(), 2u);
  for (const FitChannelReport& c : r.channels) {
    const double sigma = c.channel == FitChannel::kYawRate ? 0.004 : 0.05;
    EXPECT_NEAR(c.after.rms, sigma, 0.1 * sigma) << FitChannelColumn(c.channel);
    EXPECT_EQ(c.after.rms, c.before.rms);
    EXPECT_GT(c.after.r2, 0.999);
    EXPECT_LT(c.after.nrmse, 0.01);
  }
  // And the nominal Table 1 car does not: its yaw-rate error is many times the noise.
  const FitResult nominal = FitVehicle({Shipped("chirp_20mps_limit")}, PaperSedan(), options);
  EXPECT_GT(nominal.channels[0].after.rms, 5 * 0.004);
}

// Multiple shooting and single shooting agree (the continuity penalty leaves no gap to hide in).
TEST(Fit, SingleAndMultipleShootingAgree) {
  const FitTrace trace = Window(Shipped("chirp_20mps_limit"), 0, 300);
  FitOptions options;
  options.free = {"cornering_stiffness_N_per_rad", "yaw_inertia_kgm2"};
  options.friction_coefficient = 0.8;
  options.segments = 1;
  const FitResult single = FitVehicle({trace}, PaperSedan(), options);
  options.segments = 3;
  const FitResult multiple = FitVehicle({trace}, PaperSedan(), options);
  ASSERT_EQ(single.trace_segments[0], 1);
  ASSERT_EQ(multiple.trace_segments[0], 3);
  for (size_t j = 0; j < single.parameters.size(); ++j) {
    // Measured: 0.03 sigma apart, the same sigma to 1 %.
    EXPECT_NEAR(multiple.parameters[j].estimate, single.parameters[j].estimate,
                0.2 * single.parameters[j].std_dev);
    EXPECT_NEAR(multiple.parameters[j].std_dev, single.parameters[j].std_dev,
                0.05 * single.parameters[j].std_dev);
  }
}

// Every cost function of the problem (segments with continuity, the prior) against Ceres'
// numerical GradientChecker, at the start point and at a perturbed one, in both speed modes and
// with the Huber loss.
// Under AddressSanitizer Eigen stops trusting malloc's alignment (Memory.h) and frees by its own
// scheme, but the system's libceres (no sanitizer) allocates GradientChecker::ProbeResults'
// matrices with plain malloc: destroying them here is then a false heap-buffer-overflow.
#if defined(__SANITIZE_ADDRESS__)
#define YAWLAB_FIT_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define YAWLAB_FIT_TEST_ASAN 1
#endif
#endif

TEST(Fit, EveryCostFunctionPassesTheGradientChecker) {
#ifdef YAWLAB_FIT_TEST_ASAN
  GTEST_SKIP() << "ProbeResults crosses the Eigen allocator of a libceres built without ASan";
#endif
  Truth braking_truth;
  const FitTrace braking = Window(BrakingTrace(&braking_truth), 170, 250);
  const FitTrace chirp = Window(Shipped("chirp_20mps_limit"), 100, 250);
  struct Case {
    FitTrace trace;
    std::vector<std::string> free;
    FitLoss loss;
  };
  const std::vector<Case> cases = {
      {chirp, kAcceptanceFree, FitLoss::kNone},
      {chirp,
       {"relaxation_length_m", "roll_stiffness_Nm_per_rad", "steering_ratio"},
       FitLoss::kHuber},
      {braking,
       {"longitudinal_stiffness_N", "cornering_stiffness_N_per_rad", "friction_coefficient"},
       FitLoss::kNone}};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-1.0, 1.0);
  int checked = 0;
  for (const Case& c : cases) {
    FitOptions options;
    options.free = c.free;
    options.loss = c.loss;
    options.segments = 3;
    options.friction_coefficient = 0.8;
    FitProblem problem({c.trace}, PaperSedan(), options);
    for (int point = 0; point < 2; ++point) {
      for (const FitProblem::CostBlock& block : problem.CostBlocks()) {
        std::vector<std::vector<double>> values;
        for (size_t b = 0; b < block.parameters.size(); ++b) {
          const int size = block.cost->parameter_block_sizes()[b];
          values.emplace_back(block.parameters[b], block.parameters[b] + size);
          // Point 0: the start, with the next segment's state moved by 1e-3 of its scale (exactly
          // continuous segments make the continuity residuals differences of equal numbers).
          // Point 1: theta by up to 5 %, the states by up to 2 % of their scale.
          // The wheel spins only move up, so that no wheel's slip crosses zero, where the Dugoff
          // model has a kink in |lambda| (a free-rolling guess sits exactly on it): there the two
          // sides' derivatives differ by 0.2 %, and no derivative is right.
          const bool theta = b == 0 && block.parameters.size() > 1;
          const int omega_first = size == 15 ? 5 : 4;  // torque mode has vx first
          for (int i = 0; i < size; ++i) {
            const bool omega = !theta && size >= 14 && i >= omega_first && i < omega_first + 4;
            double amplitude = point == 0 ? (b == 2 ? 1e-3 : 0.0) : (theta ? 0.05 : 0.02);
            if (omega) amplitude = point == 0 ? 1e-3 : 0.02;
            values.back()[i] += amplitude * (omega ? 0.5 * (1.0 + jitter(rng)) : jitter(rng));
          }
        }
        std::vector<const double*> pointers;
        for (const auto& v : values) pointers.push_back(v.data());
        const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
        ceres::NumericDiffOptions numeric;
        // Ridders from a 1e-8 relative step. The model has kinks (|lambda| in Dugoff's tire,
        // where a coasting wheel's slip crosses zero every now and then between RK4 stages ~1e-7
        // apart; the s = 1 switch): Ceres' default 1e-2 straddles them and measures the kink
        // (errors up to 100 %), 1e-6 still does near the crossings (0.2 %); from 1e-8 the
        // extrapolation stays on one smooth piece and rounding is still far below the tolerance.
        numeric.ridders_relative_initial_step_size = 1e-8;
        ceres::GradientChecker checker(block.cost, no_manifolds, numeric);
        ceres::GradientChecker::ProbeResults results;
        checker.Probe(pointers.data(), 1e-4, &results);
        ASSERT_EQ(results.jacobians.size(), values.size()) << block.label << results.error_log;
        ASSERT_EQ(results.numeric_jacobians.size(), values.size()) << block.label;
        // Residuals with and without Jacobians agree (same model on double and on Jet).
        // Probe's own verdict is purely relative per entry, so it also fails entries that are
        // zero to rounding on both sides (5e-15 vs 4e-10); the check is the usual mixed one:
        // |autodiff - numeric| <= 1e-4 * |entry| + 1e-7 * (largest entry of the block).
        double worst = 0;
        std::string where;
        for (size_t b = 0; b < values.size(); ++b) {
          const ceres::Matrix& ad = results.jacobians[b];
          const ceres::Matrix& nd = results.numeric_jacobians[b];
          const double scale = std::max(ad.cwiseAbs().maxCoeff(), nd.cwiseAbs().maxCoeff());
          for (int i = 0; i < ad.rows(); ++i) {
            for (int j = 0; j < ad.cols(); ++j) {
              const double tol =
                  1e-4 * std::max(std::abs(ad(i, j)), std::abs(nd(i, j))) + 1e-7 * scale;
              const double e = std::abs(ad(i, j) - nd(i, j)) / tol;
              if (e > worst) {
                worst = e;
                where = "block " + std::to_string(b) + " (" + std::to_string(i) + ", " +
                        std::to_string(j) + "): autodiff " + std::to_string(ad(i, j)) +
                        ", numeric " + std::to_string(nd(i, j)) + ", block scale " +
                        std::to_string(scale);
              }
            }
          }
        }
        EXPECT_LE(worst, 1.0) << block.label << " point " << point << ": worst " << where;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 3 * 2 * 4);  // cases x points x (3 segments + 1 prior)
}

// The linear-range chirp never takes the tires to the friction limit: friction is not
// identifiable, the fit says so and still recovers the cornering stiffness and the yaw inertia.
TEST(Fit, WarnsThatFrictionIsNotExcitedWhenTheTraceNeverReachesTheLimit) {
  FitOptions options;
  options.free = kAcceptanceFree;
  const FitResult r = FitVehicle({Shipped("chirp_20mps_linear")}, PaperSedan(), options);
  EXPECT_TRUE(r.ok);
  EXPECT_TRUE(r.rank_deficient);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.front().find("rank-deficient"), std::string::npos) << r.warnings.front();
  EXPECT_NE(r.warnings.front().find("do not determine friction_coefficient"), std::string::npos)
      << r.warnings.front();
  EXPECT_NE(r.warnings.front().find("never reach the friction limit"), std::string::npos);
  ASSERT_EQ(r.parameters.size(), 3u);
  EXPECT_FALSE(std::isfinite(r.parameters[1].std_dev));
  EXPECT_EQ(r.parameters[1].estimate, 1.0);  // not moved from its start
  EXPECT_FALSE(std::isfinite(r.correlation[0][1]));
  const Truth truth = LoadTruth("chirp_20mps_linear");
  for (int j : {0, 2}) {
    const FitParameterReport& p = r.parameters[j];
    ASSERT_TRUE(std::isfinite(p.std_dev)) << p.name;
    const double true_value = TrueValue(truth, p.name);
    EXPECT_LT(std::abs(p.estimate - true_value), std::min(3.0 * p.std_dev, 0.05 * true_value))
        << p.name << ": " << p.estimate << " +- " << p.std_dev << ", truth " << true_value;
  }
}

// Torque mode: brake torques as inputs, vx a state fitted to the measured speed, wheel speeds
// measured; the longitudinal stiffness is recovered from the braking slip.
TEST(Fit, TorqueModeRecoversLongitudinalAndCorneringStiffnessFromBrakingInATurn) {
  Truth truth;
  const FitTrace trace = BrakingTrace(&truth);
  FitOptions options;
  options.free = {"longitudinal_stiffness_N", "cornering_stiffness_N_per_rad"};
  options.friction_coefficient = truth.mu;
  const FitResult r = FitVehicle({trace}, PaperSedan(), options);
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_EQ(r.trace_modes[0], "torques");
  ExpectRecovered(r, truth, 0.05);
  bool has_vx = false;
  for (const FitChannelReport& c : r.channels) has_vx = has_vx || c.channel == FitChannel::kVx;
  EXPECT_TRUE(has_vx);
}

// Outliers (3 % of the yaw-rate samples off by +0.3 rad/s, 3 % of the ay samples by -6 m/s^2,
// about 100 sigma) in the first 4 s of the near-limit chirp: plain least squares is pulled 4.6 %
// off (34350 N/rad), the Huber loss stays within its error bars (measured: 35990 +- 56 N/rad and
// 2751.3 +- 1.7 kg*m^2 against 36000 and 2750).
TEST(Fit, HuberLossResistsOutliers) {
  FitTrace trace = Window(Shipped("chirp_20mps_limit"), 0, 400);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double>& r = trace.measured[static_cast<int>(FitChannel::kYawRate)];
  std::vector<double>& ay = trace.measured[static_cast<int>(FitChannel::kAy)];
  for (size_t k = 50; k < r.size(); ++k) {
    if (u(rng) < 0.03) r[k] += 0.3;
    if (u(rng) < 0.03) ay[k] -= 6.0;
  }
  FitOptions options;
  options.free = {"cornering_stiffness_N_per_rad", "yaw_inertia_kgm2"};
  options.friction_coefficient = 0.8;
  options.loss = FitLoss::kHuber;
  const FitResult huber = FitVehicle({trace}, PaperSedan(), options);
  options.loss = FitLoss::kNone;
  const FitResult plain = FitVehicle({trace}, PaperSedan(), options);
  const Truth truth = LoadTruth("chirp_20mps_limit");
  ExpectRecovered(huber, truth, 0.005);
  const double c_true = truth.vehicle.front_cornering_stiffness_N_per_rad;
  EXPECT_GT(std::abs(plain.parameters[0].estimate - c_true), 0.02 * c_true);
}

TEST(FitNoise, ThirdDifferenceEstimateFindsTheNoiseUnderASmoothSignal) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (double sigma : {0.004, 0.05, 1.0}) {
    std::vector<double> y;
    for (int k = 0; k < 2000; ++k) {
      const double t = 0.01 * k;
      y.push_back(100 * sigma * std::sin(2 * 3.14159265 * 0.5 * t) + sigma * n(rng));
    }
    // The median of 2000 correlated differences: about 4 % scatter.
    EXPECT_NEAR(EstimateNoiseSigma(y), sigma, 0.12 * sigma);
    y[100] = NAN;  // an empty cell splits the runs but costs nothing else
    EXPECT_NEAR(EstimateNoiseSigma(y), sigma, 0.12 * sigma);
  }
  EXPECT_EQ(EstimateNoiseSigma({1, 2, 3}), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Inputs.

std::string InputErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(FitInputs, BadTracesAndNamesAreInputErrorsThatSayWhy) {
  const auto table = [](const std::string& text) { return ParseCsvText(text, "log.csv"); };
  EXPECT_NE(InputErrorOf([&] {
              FitTraceFromTable(table("t_s,vx_mps,yaw_rate_radps\n0,20,0\n0.01,20,0\n0.02,20,0\n"));
            }).find("no steering column"),
            std::string::npos);
  EXPECT_NE(
      InputErrorOf([&] {
        FitTraceFromTable(table("t_s,steer_sw_deg,yaw_rate_radps\n0,0,0\n0.01,0,0\n0.02,0,0\n"));
      }).find("no speed input"),
      std::string::npos);
  EXPECT_NE(InputErrorOf([&] {
              FitTraceFromTable(table("t_s,steer_sw_deg,vx_mps\n0,0,20\n0.01,0,20\n0.02,0,20\n"));
            }).find("no measured output"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] {
              FitTraceFromTable(
                  table("t_s,steer_sw_deg,vx_mps,ay_mps2,brake_fl_Nm\n0,0,20,0,0\n0.01,0,20,0,0\n"
                        "0.02,0,20,0,0\n"));
            }).find("missing brake_fr_Nm, brake_rl_Nm, brake_rr_Nm"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] {
              FitTraceFromTable(
                  table("t_s,steer_sw_deg,vx_mps,ay_mps2\n0,0,20,0\n0.01,,20,0\n0.02,0,20,0\n"));
            }).find("log.csv:3"),
            std::string::npos);
  // A bad cell: ReadCsv names the line and the column.
  EXPECT_NE(InputErrorOf([&] { table("t_s,steer_sw_deg\n0,0\n0.01,abc\n"); }).find("log.csv:3"),
            std::string::npos);
  // An empty speed cell in prescribed-speed mode.
  EXPECT_NE(InputErrorOf([&] {
              const FitTrace f = FitTraceFromTable(table(
                  "t_s,steer_sw_deg,vx_mps,ay_mps2\n0,0,20,0\n0.01,0,,0\n0.02,0,20,0\n0.03,0,20,"
                  "0\n"));
              FitVehicle({f}, PaperSedan(), FitOptions());
            }).find("log.csv:3: column 'vx_mps'"),
            std::string::npos);
  const std::string bad_free =
      InputErrorOf([] { CheckFreeNames({"cornering_stifness_N_per_rad"}); });
  EXPECT_NE(bad_free.find("did you mean 'cornering_stiffness_N_per_rad'"), std::string::npos)
      << bad_free;
  EXPECT_NE(InputErrorOf([] {
              CheckFreeNames({"mass_kg", "mass_kg"});
            }).find("twice"),
            std::string::npos);
  FitOptions noise;
  noise.noise = {{"yaw_rate", 0.01}};
  EXPECT_NE(InputErrorOf([&] {
              FitVehicle({Window(Shipped("chirp_20mps_limit"), 0, 50)}, PaperSedan(), noise);
            }).find("did you mean 'yaw_rate_radps'"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([] {
              LoadFitTrace(kTraceDir + "/chirp_20mps_limit.csv", {{"YawRate", "yaw_rate_radps"}});
            }).find("no column 'YawRate'"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([] {
              LoadFitTrace(kTraceDir + "/chirp_20mps_limit.csv", {{"ay_mps2", "lateral_acc"}});
            }).find("not a column the fit reads"),
            std::string::npos);
}

TEST(FitInputs, ColumnMapRenamesALogsColumnsIncludingTime) {
  const std::string dir = ::testing::TempDir() + "/fit_map";
  EnsureDirectory(dir);
  WriteFileAtomic(dir + "/log.csv",
                  "time,SWA,speed,YawRate\n0,0,20,0\n0.01,1,20,0.001\n0.02,2,20,0.002\n0.03,3,"
                  "20,0.003\n");
  const FitTrace f = LoadFitTrace(dir + "/log.csv", {{"time", "t_s"},
                                                     {"SWA", "steer_sw_deg"},
                                                     {"speed", "vx_mps"},
                                                     {"YawRate", "yaw_rate_radps"}});
  EXPECT_EQ(f.t_s.size(), 4u);
  EXPECT_FALSE(f.steer_is_road_wheel);
  EXPECT_EQ(f.steer[3], 3.0);
  EXPECT_TRUE(f.Has(FitChannel::kYawRate));
  EXPECT_FALSE(f.Has(FitChannel::kAy));
}

// ---------------------------------------------------------------------------------------------
// The command line.

using test::RunYawlab;
using test::YawlabRun;

TEST(FitCli, BadFreeNameExitsTwoWithTheNearestName) {
  const YawlabRun r = RunYawlab("fit --free cornering_stifness,yaw_inertia_kgm2");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("unknown parameter 'cornering_stifness'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("did you mean 'cornering_stiffness_N_per_rad'"), std::string::npos) << r.err;
  const YawlabRun missing = RunYawlab("fit --trace " + kTraceDir + "/no_such.csv");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("no_such.csv"), std::string::npos) << missing.err;
  const YawlabRun loss = RunYawlab("fit --loss cauchy");
  EXPECT_EQ(loss.exit_code, 2);
  EXPECT_NE(loss.err.find("huber or none"), std::string::npos) << loss.err;
}

// The fitted vehicle file keeps the key names and reads back through LoadVehicle with the fitted
// values; the report folder has report.md, fit.json and the curves.
TEST(FitCli, FittedVehicleFileRoundTripsThroughLoadVehicle) {
  const std::string dir = ::testing::TempDir() + "/fit_cli";
  std::filesystem::remove_all(dir);
  EnsureDirectory(dir);
  const std::string out = dir + "/fitted.json";
  const YawlabRun r = RunYawlab("fit --trace " + kTraceDir +
                                "/chirp_20mps_linear.csv --free cornering_stiffness_N_per_rad,"
                                "yaw_inertia_kgm2 --mu 0.8 --out " +
                                out + " --report " + dir + "/report");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("cornering_stiffness_N_per_rad"), std::string::npos) << r.out;
  const NamedVehicle fitted = LoadNamedVehicle(out);
  EXPECT_EQ(fitted.name, "paper_sedan_fit");
  EXPECT_NEAR(fitted.params.front_cornering_stiffness_N_per_rad, 36000.0, 0.05 * 36000.0);
  EXPECT_NEAR(fitted.params.yaw_inertia_kgm2, 2750.0, 0.05 * 2750.0);
  EXPECT_EQ(fitted.params.mass_kg, PaperSedan().mass_kg);
  const nlohmann::json report = ParseJsonFile(dir + "/report/fit.json");
  ASSERT_EQ(report["parameters"].size(), 2u);
  // The file holds exactly the reported estimates (shortest round-trip numbers).
  EXPECT_EQ(report["parameters"][0]["estimate"].get<double>(),
            fitted.params.front_cornering_stiffness_N_per_rad);
  EXPECT_EQ(report["parameters"][1]["estimate"].get<double>(), fitted.params.yaw_inertia_kgm2);
  EXPECT_TRUE(std::filesystem::exists(dir + "/report/report.md"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/report/fit_curves_chirp_20mps_linear.csv"));
  // And in-process: VehicleToJson -> ReadVehicle gives back the same bits.
  const std::string text = VehicleToJson(fitted.params, "x", "");
  const VehicleParamsd back = ReadVehicle(ParseJsonText(text, "x.json"), "x.json");
  EXPECT_EQ(back.front_cornering_stiffness_N_per_rad,
            fitted.params.front_cornering_stiffness_N_per_rad);
}

// Every malformed trace of the corpus (tests/data/malformed) through the command: exit 2, the
// message (file and line) on stderr, and neither the vehicle file nor the report written.
TEST(FitCli, MalformedTracesExitTwoWithTheLineAndWriteNothing) {
  const std::string corpus = std::string(YAWLAB_TEST_DIR) + "/data/malformed";
  std::ifstream expect(corpus + "/expect.txt");
  const std::string dir = ::testing::TempDir() + "/fit_malformed";
  std::filesystem::remove_all(dir);
  EnsureDirectory(dir);
  int checked = 0;
  for (std::string line; std::getline(expect, line);) {
    if (line.rfind("trace_", 0) != 0) continue;
    std::istringstream fields(line);
    std::string file, substring;
    std::getline(fields, file, '\t');
    std::getline(fields, substring, '\t');
    const YawlabRun r =
        RunYawlab("fit --trace " + corpus + "/" + file + " --free yaw_inertia_kgm2 --out " + dir +
                  "/v.json --report " + dir + "/report");
    EXPECT_EQ(r.exit_code, 2) << file;
    EXPECT_NE(r.err.find(substring), std::string::npos) << file << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/v.json")) << file;
    EXPECT_FALSE(std::filesystem::exists(dir + "/report")) << file;
    ++checked;
  }
  EXPECT_GE(checked, 15);
}

// The README's `yawlab fit` examples (an indented "$ build/cli/yawlab fit ..." line, "\"
// continuations, then the lines it prints) print what the README says, run from a scratch folder
// with `data` linked to the repository's. Skipped while the README has no such example.
TEST(FitCli, ReadmeExamplesReproduceTheirOutput) {
  const std::string source = std::string(YAWLAB_TEST_DIR) + "/..";
  // YAWLAB_FIT_README checks a draft of the text before it goes into README.md.
  const char* draft = std::getenv("YAWLAB_FIT_README");
  std::ifstream readme(draft != nullptr ? std::string(draft) : source + "/README.md");
  const std::string prefix = "    $ build/cli/yawlab fit";
  int examples = 0;
  for (std::string line; std::getline(readme, line);) {
    if (line.rfind(prefix, 0) != 0) continue;
    std::string args = line.substr(std::string("    $ build/cli/yawlab ").size());
    while (!args.empty() && args.back() == '\\') {
      args.pop_back();
      std::getline(readme, line);
      args += line.substr(line.find_first_not_of(' '));
    }
    std::vector<std::string> expected;
    while (std::getline(readme, line) && line.rfind("    ", 0) == 0) {
      expected.push_back(line.substr(4));
    }
    const std::string dir = ::testing::TempDir() + "/fit_readme";
    std::filesystem::remove_all(dir);
    EnsureDirectory(dir);
    std::filesystem::create_directory_symlink(source + "/data", dir + "/data");
    const YawlabRun run = RunYawlab(args, dir);
    EXPECT_EQ(run.exit_code, 0) << args << ": " << run.err;
    std::istringstream printed(run.out);
    std::vector<std::string> lines;
    for (std::string l; std::getline(printed, l);) lines.push_back(l);
    EXPECT_EQ(lines, expected) << "README example 'yawlab " << args
                               << "' no longer prints what the README says";
    ++examples;
  }
  if (examples == 0) GTEST_SKIP() << "README.md has no yawlab fit example yet";
}

}  // namespace
}  // namespace yawlab
