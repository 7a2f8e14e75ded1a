// Distributions in uncertainty files (tuning/distributions.h): the loader's errors name the file
// and the key for every bad case, the transforms, the per-sample stream, and a sample applied to a
// scenario.
#include "tuning/distributions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "sim/io/scenario_io.h"
#include "tests/test_support.h"
#include "tuning/uncertainty.h"

namespace yawlab {
namespace {

std::string Data(const std::string& rel) { return std::string(YAWLAB_DATA_DIR) + "/" + rel; }

// An uncertainty file whose one distribution is `distribution` (a JSON object's inside).
std::string WriteSet(const std::string& name, const std::string& distribution) {
  const std::string path = testing::TempDir() + "/dist_" + name + ".json";
  std::ofstream(path) << R"({"name": "t", "distributions": [
      {"name": "ok", "keys": ["plant_factors.mass_kg"], "type": "uniform", "min": 1, "max": 1.1},
      {)" << distribution
                      << "}]}";
  return path;
}

struct BadCase {
  const char* name;
  const char* distribution;
  const char* key;   // the key path the message must name
  const char* says;  // and a part of what it says
};

TEST(Distributions, EveryBadCaseIsAnInputErrorNamingTheFileAndTheKey) {
  const BadCase cases[] = {
      {"unknown_field", R"("name": "m", "keys": ["sensors.ay_bias_mps2"], "type": "normal",
          "mean": 0, "sigm": 0.1, "min": -1, "max": 1)",
       "distributions[1].sigm", "did you mean 'sigma'"},
      {"unknown_target", R"("name": "m", "keys": ["plant_factors.yaw_inertia"], "type": "uniform",
          "min": 1, "max": 2)",
       "distributions[1].keys[0]", "did you mean 'plant_factors.yaw_inertia_kgm2'"},
      {"negative_sigma", R"("name": "m", "keys": ["road.friction_offset"], "type": "normal",
          "mean": 0, "sigma": -0.1, "min": -0.2, "max": 0.2)",
       "distributions[1].sigma", "standard deviation >= 0"},
      {"min_above_max", R"("name": "m", "keys": ["road.friction_offset"], "type": "uniform",
          "min": 0.2, "max": -0.2)",
       "distributions[1].max", "expected max >= min"},
      {"probabilities_sum", R"("name": "m", "keys": ["sensors.yaw_rate_bias_radps"],
          "type": "discrete", "values": [0, 0.01], "probabilities": [0.5, 0.4999999])",
       "distributions[1].probabilities", "sum to 0.9999999"},
      {"probabilities_count", R"("name": "m", "keys": ["sensors.yaw_rate_bias_radps"],
          "type": "discrete", "values": [0, 0.01], "probabilities": [1])",
       "distributions[1].probabilities", "expected 2 probabilities"},
      {"min_string", R"("name": "m", "keys": ["road.friction_offset"], "type": "uniform",
          "min": "low", "max": 0.1)",
       "distributions[1].min", "expected a number"},
      {"keys_not_array", R"("name": "m", "keys": "road.friction_offset", "type": "uniform",
          "min": 0, "max": 0.1)",
       "distributions[1].keys", "expected a non-empty array"},
      {"key_number", R"("name": "m", "keys": [3], "type": "uniform", "min": 0, "max": 0.1)",
       "distributions[1].keys[0]", "expected a key name"},
      {"type_unknown", R"("name": "m", "keys": ["road.friction_offset"], "type": "gauss",
          "min": 0, "max": 0.1)",
       "distributions[1].type", "normal"},
      {"out_of_range", R"("name": "m", "keys": ["plant_factors.yaw_inertia_kgm2"],
          "type": "uniform", "min": 1, "max": 20)",
       "distributions[1].max", "[0.1, 10]"},
      {"mean_outside", R"("name": "m", "keys": ["road.friction_offset"], "type": "normal",
          "mean": 0.5, "sigma": 0.1, "min": -0.1, "max": 0.1)",
       "distributions[1].mean", "within [min, max]"},
      {"sigma_string", R"("name": "m", "keys": ["road.friction_offset"], "type": "normal",
          "mean": 0, "sigma": "wide", "min": -0.1, "max": 0.1)",
       "distributions[1].sigma", "expected a number"},
      {"key_twice", R"("name": "m", "keys": ["plant_factors.mass_kg"], "type": "uniform",
          "min": 1, "max": 1.2)",
       "distributions[1].keys[0]", "already set"},
      {"name_twice", R"("name": "ok", "keys": ["road.friction_offset"], "type": "uniform",
          "min": 0, "max": 0.1)",
       "distributions[1].name", "earlier distribution"},
  };
  for (const BadCase& c : cases) {
    const std::string path = WriteSet(c.name, c.distribution);
    const std::string message = test::ErrorOf([&] { LoadUncertaintySet(path, false); });
    EXPECT_TRUE(test::Contains(message, path)) << c.name;
    EXPECT_TRUE(test::Contains(message, std::string("'") + c.key + "'")) << c.name;
    EXPECT_TRUE(test::Contains(message, c.says)) << c.name;
  }
}

TEST(Distributions, ProbabilitiesWithinTheToleranceLoad) {
  const std::string path = WriteSet("tolerance", R"("name": "m", "keys": ["road.friction_offset"],
      "type": "discrete", "values": [0, 0.1], "probabilities": [0.5, 0.5000000000005])");
  EXPECT_EQ(LoadUncertaintySet(path, false).distributions.size(), 2u);
}

TEST(Distributions, MontecarloNeedsDistributionsAndTuneNeedsCorners) {
  const std::string corners = Data("uncertainty/paper_corners.json");
  const UncertaintySet set = LoadUncertaintySet(corners);
  EXPECT_EQ(set.corners.size(), 8u);
  EXPECT_TRUE(set.distributions.empty());
  EXPECT_TRUE(test::Contains(test::ErrorOf([&] { LoadUncertaintySet(corners, false); }),
                             "'distributions'"));
  const std::string sampled = Data("uncertainty/paper_montecarlo.json");
  EXPECT_TRUE(test::Contains(test::ErrorOf([&] { LoadUncertaintySet(sampled); }), "'corners'"));
  EXPECT_EQ(LoadUncertaintySet(sampled, false).distributions.size(), 6u);
}

TEST(Distributions, TransformsAreTheInverseDistributionFunctions) {
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, 1e-14);
  EXPECT_NEAR(NormalQuantile(1e-10), -6.361340902404056, 1e-12);
  for (double x : {-7.0, -2.5, -0.3, 0.0, 0.8, 3.0}) {
    EXPECT_NEAR(NormalQuantile(NormalCdf(x)), x, 1e-11 * std::max(1.0, std::abs(x))) << x;
  }
  UncertaintyDistribution u;
  u.min = 2.0;
  u.max = 4.0;
  EXPECT_DOUBLE_EQ(u.Quantile(0.0), 2.0);
  EXPECT_DOUBLE_EQ(u.Quantile(0.25), 2.5);
  UncertaintyDistribution n;
  n.kind = UncertaintyDistribution::Kind::kNormal;
  n.mean = 1.0;
  n.sigma = 0.5;
  n.min = 0.0;
  n.max = 3.0;
  const double a = NormalCdf(-2.0), b = NormalCdf(4.0);      // the standardised bounds -2 and 4
  EXPECT_NEAR(n.Quantile((0.5 - a) / (b - a)), 1.0, 1e-12);  // the mean is the median
  for (double p : {0.0, 1e-12, 0.3, 0.999999999999}) {
    const double x = n.Quantile(p);
    EXPECT_GE(x, 0.0);
    EXPECT_LE(x, 3.0);
  }
  // The truncated normal's distribution function at its quantile is the probability.
  EXPECT_NEAR((NormalCdf((n.Quantile(0.7) - 1.0) / 0.5) - a) / (b - a), 0.7, 1e-13);
  UncertaintyDistribution d;
  d.kind = UncertaintyDistribution::Kind::kDiscrete;
  d.values = {10, 20, 30};
  d.probabilities = {0.25, 0.0, 0.75};
  EXPECT_EQ(d.Quantile(0.0), 10);
  EXPECT_EQ(d.Quantile(0.2499), 10);
  EXPECT_EQ(d.Quantile(0.25), 30);
  EXPECT_EQ(d.Quantile(0.9999999999), 30);
}

TEST(Distributions, ASampleDependsOnTheSeedAndItsIndexOnly) {
  const UncertaintySet set = LoadUncertaintySet(Data("uncertainty/paper_montecarlo.json"), false);
  const DrawnSample a = DrawSample(set.distributions, 7, 123);
  const DrawnSample b = DrawSample(set.distributions, 7, 123);
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(a.sensor_seed, b.sensor_seed);
  EXPECT_NE(DrawSample(set.distributions, 7, 124).values, a.values);
  EXPECT_NE(DrawSample(set.distributions, 8, 123).values, a.values);
  EXPECT_LE(a.sensor_seed, 2147483647u);
  // The draws fill their ranges (a coarse check over 2000 samples).
  double lo = 10, hi = -10;
  for (std::uint64_t i = 0; i < 2000; ++i) {
    const double v = DrawSample(set.distributions, 1, i).values[0];
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  EXPECT_LT(lo, 1.001);
  EXPECT_GT(hi, 1.099);
}

TEST(Distributions, ASampleReplacesFactorsShiftsFrictionAndSetsTheSensors) {
  const std::string path = testing::TempDir() + "/dist_apply.json";
  std::ofstream(path) << R"({"name": "t", "distributions": [
      {"name": "k", "keys": ["plant_factors.yaw_inertia_kgm2"], "type": "uniform", "min": 1.3,
       "max": 1.3},
      {"name": "mu", "keys": ["road.friction_offset"], "type": "uniform", "min": -0.5, "max": -0.5},
      {"name": "b", "keys": ["sensors.yaw_rate_bias_radps"], "type": "discrete", "values": [0.01],
       "probabilities": [1]},
      {"name": "v", "keys": ["initial_speed_factor"], "type": "uniform", "min": 0.5, "max": 0.5}]})";
  const UncertaintySet set = LoadUncertaintySet(path, false);
  const Scenario base = LoadScenario(Data("scenarios/jturn_slippery.json"));
  const DrawnSample drawn = DrawSample(set.distributions, 1, 0);
  const Scenario s = ApplySample(base, set.distributions, drawn);
  EXPECT_DOUBLE_EQ(s.plant_factors.at("yaw_inertia_kgm2"), 1.3);
  EXPECT_DOUBLE_EQ(s.plant_factors.at("mass_kg"), 1.1);  // the scenario's own stays
  EXPECT_DOUBLE_EQ(s.friction.mu, 0.05);                 // 0.4 - 0.5, clamped
  EXPECT_DOUBLE_EQ(s.sensors.yaw_rate_bias_radps, 0.01);
  EXPECT_EQ(s.sensors.seed, drawn.sensor_seed);
  EXPECT_DOUBLE_EQ(s.initial_speed_mps, 0.5 * base.initial_speed_mps);
}

TEST(Distributions, AnImpossibleSampledPlantIsAnInputError) {
  const std::string path = testing::TempDir() + "/dist_impossible.json";
  std::ofstream(path) << R"({"name": "t", "distributions": [
      {"name": "s", "keys": ["plant_factors.sprung_mass_kg"], "type": "uniform", "min": 1.5,
       "max": 1.5}]})";
  const UncertaintySet set = LoadUncertaintySet(path, false);
  const Scenario base = LoadScenario(Data("scenarios/jturn_slippery.json"));
  const std::string message = test::ErrorOf(
      [&] { ApplySample(base, set.distributions, DrawSample(set.distributions, 1, 0)); });
  EXPECT_TRUE(test::Contains(message, "plant_factors"));
}

}  // namespace
}  // namespace yawlab
