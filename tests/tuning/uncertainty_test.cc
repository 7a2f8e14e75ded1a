// Uncertainty sets (tuning/uncertainty.h): the shipped default, and corners that would make an
// impossible plant are input errors naming the corner.
#include "tuning/uncertainty.h"

#include <gtest/gtest.h>

#include <fstream>

#include "model/io/errors.h"
#include "sim/io/scenario_io.h"
#include "tests/test_support.h"

namespace yawlab {
namespace {

std::string Data(const std::string& rel) { return std::string(YAWLAB_DATA_DIR) + "/" + rel; }

TEST(Uncertainty, ShippedSetIsTheEightCornersOfTuningMd) {
  const UncertaintySet set = LoadUncertaintySet(Data("uncertainty/paper_corners.json"));
  ASSERT_EQ(set.corners.size(), 8u);
  const auto ranges = set.FactorRanges();
  EXPECT_DOUBLE_EQ(ranges.at("mass_kg").second, 1.1);
  EXPECT_DOUBLE_EQ(ranges.at("yaw_inertia_kgm2").second, 1.15);
  EXPECT_DOUBLE_EQ(ranges.at("front_cornering_stiffness_N_per_rad").first, 0.85);
  EXPECT_DOUBLE_EQ(set.FrictionOffsetRange().first, -0.1);
  const Scenario s = LoadScenario(Data("scenarios/jturn_slippery.json"));
  const Scenario on = ApplyCorner(s, set.corners[7]);  // tire -15 % at mu - 0.1
  EXPECT_NEAR(on.friction.mu, 0.3, 1e-12);
  EXPECT_NEAR(on.Plant().front_cornering_stiffness_N_per_rad, 0.85 * 40000, 1e-9);
  EXPECT_DOUBLE_EQ(on.Plant().mass_kg, 1280.0);  // the corner replaces the scenario's factors
}

TEST(Uncertainty, ACornerThatMakesAnImpossiblePlantIsAnInputError) {
  const std::string path = testing::TempDir() + "/bad_corner.json";
  std::ofstream(path) << R"({"name": "bad", "corners": [
      {"name": "ok", "plant_factors": {}},
      {"name": "heavy_body", "plant_factors": {"sprung_mass_kg": 1.2}}]})";
  const UncertaintySet set = LoadUncertaintySet(path);
  const Scenario s = LoadScenario(Data("scenarios/jturn_slippery.json"));
  EXPECT_NO_THROW(ApplyCorner(s, set.corners[0]));
  const std::string message = test::ErrorOf([&] { ApplyCorner(s, set.corners[1]); });
  EXPECT_TRUE(test::Contains(message, path));
  EXPECT_TRUE(test::Contains(message, "corners[1].plant_factors"));
}

}  // namespace
}  // namespace yawlab
