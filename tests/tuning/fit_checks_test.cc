// Issue #10's quiet failures, now loud: the data checks (tuning/fit_data_checks.h) catch a log in
// the wrong units or sign convention before fitting (exit 2, naming the mistake and its factor),
// --map converts units and flips signs, and the quality gate (tuning/fit_quality.h) refuses a fit
// that does not reproduce the data, sits at a bound or cannot tell a direction (exit 1, no --out).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "model/io/atomic_file.h"
#include "model/io/csv.h"
#include "model/io/json_reader.h"
#include "model/io/vehicle_io.h"
#include "model/units.h"
#include "tests/run_yawlab.h"
#include "tests/test_support.h"
#include "tuning/fit.h"
#include "tuning/fit_data_checks.h"
#include "tuning/fit_quality.h"

namespace yawlab {
namespace {

using test::Contains;
using test::RunYawlab;
using test::YawlabRun;

const std::string kDataDir = YAWLAB_DATA_DIR;
const std::string kLimit = kDataDir + "/traces/chirp_20mps_limit.csv";

// The shipped near-limit chirp with its columns renamed, scaled and sign-flipped as a logger
// might have them: {column: (new name, factor)}.
std::string Relabelled(const std::string& name,
                       const std::map<std::string, std::pair<std::string, double>>& change) {
  CsvTable table = ReadCsv(kLimit);
  for (size_t j = 0; j < table.columns.size(); ++j) {
    const auto it = change.find(table.columns[j]);
    if (it == change.end()) continue;
    table.columns[j] = it->second.first;
    for (std::vector<double>& row : table.rows) row[j] *= it->second.second;
  }
  const std::string dir = ::testing::TempDir() + "/fit_checks";
  EnsureDirectory(dir);
  const std::string path = dir + "/" + name + ".csv";
  WriteFileAtomic(path, CsvTableText(table));
  return path;
}

const double kDeg = 180.0 / kPi;
const double kG = 9.80665;

TEST(FitDataChecks, TheShippedTracesPass) {
  const VehicleParamsd p = LoadVehicle(kDataDir + "/vehicles/paper_sedan.json");
  for (const char* name : {"chirp_20mps_limit", "chirp_20mps_linear"}) {
    const DataCheckResult r =
        CheckTraceKinematics(LoadFitTrace(kDataDir + "/traces/" + name + ".csv"), p);
    EXPECT_TRUE(r.ay_checked && r.yaw_checked) << name;
    // ay = vx*r + dvy/dt; without a vy column the dvy/dt part is missing (ratio below 1).
    EXPECT_GT(r.ay_ratio, 0.7) << name;
    EXPECT_LT(r.ay_ratio, 1.0) << name;
    EXPECT_GT(r.yaw_gain, 0.15) << name;  // smoothed over 0.5 s, a 2 Hz chirp's gain is low
    EXPECT_EQ(r.message, "") << name;
  }
}

// The log: km/h, deg/s and g, renamed with --map. It fitted C = 1280 N/rad and exited 0.
TEST(FitDataChecks, KmhDegPerSecondAndGExitTwoNamingEachWithItsFactor) {
  const std::string log = Relabelled("units", {{"vx_mps", {"Speed", 3.6}},
                                               {"yaw_rate_radps", {"YawRate", kDeg}},
                                               {"ay_mps2", {"LatAcc", 1.0 / kG}}});
  const YawlabRun r = RunYawlab("fit --trace " + log +
                                " --map Speed=vx_mps,YawRate=yaw_rate_radps,LatAcc=ay_mps2 --free "
                                "cornering_stiffness_N_per_rad,yaw_inertia_kgm2");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(Contains(r.err, log + ": data check failed")) << r.err;
  EXPECT_TRUE(Contains(r.err, "vx_mps looks like km/h (factor 3.6)")) << r.err;
  EXPECT_TRUE(Contains(r.err, "yaw_rate_radps looks like deg/s (factor 57.3)")) << r.err;
  EXPECT_TRUE(Contains(r.err, "ay_mps2 looks like g (factor 9.81)")) << r.err;
  // --map with the units converts them: the same fit recovers the truth (36000 N/rad, 2750).
  const std::string dir = ::testing::TempDir() + "/fit_checks/units_fit";
  const YawlabRun ok = RunYawlab(
      "fit --trace " + log +
      " --map Speed[km/h]=vx_mps,YawRate[deg/s]=yaw_rate_radps,LatAcc[g]=ay_mps2 --mu 0.8 "
      "--free cornering_stiffness_N_per_rad,yaw_inertia_kgm2 --report " +
      dir);
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const nlohmann::json report = ParseJsonFile(dir + "/fit.json");
  EXPECT_NEAR(report["parameters"][0]["estimate"].get<double>(), 36000.0, 0.01 * 36000.0);
  EXPECT_NEAR(report["parameters"][1]["estimate"].get<double>(), 2750.0, 0.01 * 2750.0);
  EXPECT_TRUE(report["quality_gate"]["passed"].get<bool>());
}

TEST(FitDataChecks, OneWrongUnitIsNamedAlone) {
  const std::string log = Relabelled("deg", {{"yaw_rate_radps", {"yaw_rate_radps", kDeg}}});
  const YawlabRun r = RunYawlab("fit --trace " + log);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(Contains(r.err, "yaw_rate_radps looks like deg/s")) << r.err;
  EXPECT_FALSE(Contains(r.err, "km/h")) << r.err;
  EXPECT_FALSE(Contains(r.err, "looks like g")) << r.err;
  const std::string g_log = Relabelled("g", {{"ay_mps2", {"ay_mps2", 1.0 / kG}}});
  const YawlabRun g = RunYawlab("fit --trace " + g_log);
  EXPECT_EQ(g.exit_code, 2) << g.err;
  EXPECT_TRUE(Contains(g.err, "ay_mps2 looks like g (factor 9.81)")) << g.err;
  EXPECT_FALSE(Contains(g.err, "deg/s")) << g.err;
}

// The ISO 8855 log: yaw rate and ay flipped, steering not. It fitted C = 14081 and exited
// 0.
TEST(FitDataChecks, YawRateAndAyAgainstTheSteeringExitTwoAsASignConvention) {
  const std::string log = Relabelled(
      "iso", {{"yaw_rate_radps", {"yaw_rate_radps", -1.0}}, {"ay_mps2", {"ay_mps2", -1.0}}});
  const YawlabRun r = RunYawlab("fit --trace " + log + " --free cornering_stiffness_N_per_rad");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(Contains(r.err, "sign convention")) << r.err;
  EXPECT_TRUE(Contains(r.err, "ISO 8855")) << r.err;
  EXPECT_TRUE(Contains(r.err, "yaw rate / (vx*delta/l) at low ay = -")) << r.err;
  // -NAME flips them back: the model validation then runs (exit 0).
  const YawlabRun ok =
      RunYawlab("fit --trace " + log + " --map -yaw_rate_radps=yaw_rate_radps,-ay_mps2=ay_mps2");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  // ay flipped alone contradicts the yaw rate and speed: named as ay's sign.
  const std::string ay_log = Relabelled("ay_sign", {{"ay_mps2", {"ay_mps2", -1.0}}});
  const DataCheckResult ay = CheckTraceKinematics(
      LoadFitTrace(ay_log), LoadVehicle(kDataDir + "/vehicles/paper_sedan.json"));
  EXPECT_LT(ay.ay_ratio, -0.6);
  EXPECT_TRUE(Contains(ay.message, "ay_mps2 has the other sign")) << ay.message;
  EXPECT_NE(ay.message, "");
}

TEST(FitMap, UnitsAndSignsConvertAndBadUnitsAreNamed) {
  EXPECT_DOUBLE_EQ(MapUnitFactor("vx_mps", "km/h"), 1.0 / 3.6);
  EXPECT_DOUBLE_EQ(MapUnitFactor("yaw_rate_radps", "deg/s"), kPi / 180.0);
  EXPECT_DOUBLE_EQ(MapUnitFactor("ay_mps2", "g"), 9.80665);
  EXPECT_DOUBLE_EQ(MapUnitFactor("delta_rw_rad", "deg"), kPi / 180.0);
  const std::string e = test::ErrorOf([] { MapUnitFactor("vx_mps", "deg/s"); });
  EXPECT_TRUE(Contains(e, "'deg/s' is not a unit of vx_mps; it takes m/s, km/h, mph")) << e;
  const YawlabRun r = RunYawlab("fit --trace " + kLimit + " --map vx_mps[knots]=vx_mps");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(Contains(r.err, "'knots' is not a unit of vx_mps")) << r.err;
  const FitTrace flipped = LoadFitTrace(kLimit, {{"-yaw_rate_radps[deg/s]", "yaw_rate_radps"}});
  const FitTrace plain = LoadFitTrace(kLimit);
  const auto& a = flipped.measured[static_cast<int>(FitChannel::kYawRate)];
  const auto& b = plain.measured[static_cast<int>(FitChannel::kYawRate)];
  EXPECT_DOUBLE_EQ(a[100], -b[100] * kPi / 180.0);
}

// ---------------------------------------------------------------------------------------------
// The quality gate.

TEST(FitQualityGate, AStronglyCorrelatedPairIsAnUnidentifiableDirection) {
  FitResult r;
  r.solved = true;
  r.parameters.resize(2);
  r.parameters[0] = {"a", "1", 1, 10, 4.0, 0, 100, false};  // 40 % relative std dev each
  r.parameters[1] = {"b", "1", 1, 10, 4.0, 0, 100, false};
  r.correlation = {{1, 0.999}, {0.999, 1}};
  FitOptions o;
  EvaluateQualityGate(o, &r);
  EXPECT_FALSE(r.gate_passed);
  ASSERT_EQ(r.weak_directions.size(), 1u);
  EXPECT_TRUE(Contains(r.weak_directions[0], "0.71 a + 0.71 b")) << r.weak_directions[0];
  EXPECT_EQ(r.determined.size(), 0u);
  // Uncorrelated, the same sigmas are two directions of 40 %: determined poorly, but determined.
  r.correlation = {{1, 0}, {0, 1}};
  EvaluateQualityGate(o, &r);
  EXPECT_TRUE(r.gate_passed);
  EXPECT_EQ(r.undetermined.size(), 2u);  // relative std dev 40 % > 10 %
}

TEST(FitQualityGate, TheReadmeFitPassesAndSaysWhatTheDataDetermine) {
  const YawlabRun r =
      RunYawlab("fit --free cornering_stiffness_N_per_rad,friction_coefficient,yaw_inertia_kgm2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Contains(r.out, "quality gate: PASSED")) << r.out;
  EXPECT_TRUE(Contains(r.out,
                       "the data determine: cornering_stiffness_N_per_rad, friction_coefficient, "
                       "yaw_inertia_kgm2"))
      << r.out;
}

// Friction in a log that never reaches the limit: rank-deficient. Exit 1, no --out, a report.
TEST(FitQualityGate, AnUnexcitedFrictionFailsAndTheReportSaysWhy) {
  const std::string dir = ::testing::TempDir() + "/fit_gate_friction";
  std::filesystem::remove_all(dir);
  const YawlabRun r = RunYawlab("fit --trace " + kDataDir +
                                "/traces/chirp_20mps_linear.csv --free "
                                "cornering_stiffness_N_per_rad,friction_coefficient --out " +
                                dir + "/fitted.json --report " + dir + "/report");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/fitted.json"));
  EXPECT_TRUE(Contains(r.out, "quality gate: FAILED")) << r.out;
  EXPECT_TRUE(Contains(r.out, "the data do not determine: friction_coefficient")) << r.out;
  EXPECT_TRUE(Contains(r.err, "quality gate")) << r.err;
  const nlohmann::json report = ParseJsonFile(dir + "/report/fit.json");
  EXPECT_FALSE(report["quality_gate"]["passed"].get<bool>());
  EXPECT_TRUE(Contains(report["quality_gate"]["failures"].dump(), "rank-deficient"));
  EXPECT_TRUE(Contains(test::Slurp(dir + "/report/report.md"), "## Quality gate"));
}

TEST(FitQualityGate, ALowRSquaredFails) {
  const YawlabRun r = RunYawlab(
      "fit --free cornering_stiffness_N_per_rad,yaw_inertia_kgm2 --mu 0.8 --min-r2 0.9999");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(Contains(r.out, "chirp_20mps_limit yaw_rate_radps: R^2 after the fit 0.99")) << r.out;
  EXPECT_TRUE(Contains(r.out, "< --min-r2 0.9999")) << r.out;
}

// The unit mistake past the data checks: Iz runs to its bound, as in the issue; now exit 1.
TEST(FitQualityGate, AParameterAtItsBoundFails) {
  const std::string log = Relabelled("deg_gate", {{"yaw_rate_radps", {"yaw_rate_radps", kDeg}}});
  const YawlabRun r = RunYawlab("fit --trace " + log +
                                " --no-data-checks --free cornering_stiffness_N_per_rad,"
                                "yaw_inertia_kgm2");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(Contains(r.out, "quality gate: FAILED")) << r.out;
  EXPECT_TRUE(Contains(r.out, "R^2 after the fit")) << r.out;
}

}  // namespace
}  // namespace yawlab
