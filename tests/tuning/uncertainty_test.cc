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

// "plant_factors": "scenario" keeps each scenario's own plant (the scenario as shipped, with the
// corner's friction offset); any other string is an error naming the key; FactorRanges, the box
// relative to the nominal vehicle, leaves such corners out.
TEST(Uncertainty, ACornerMayKeepTheScenariosOwnPlant) {
  const std::string path = testing::TempDir() + "/scenario_corner.json";
  std::ofstream(path) << R"({"name": "kept", "corners": [
      {"name": "heavy", "plant_factors": {"mass_kg": 1.2}},
      {"name": "as_shipped", "plant_factors": "scenario"},
      {"name": "shipped_icier", "plant_factors": "scenario", "friction_offset": -0.1}]})";
  const UncertaintySet set = LoadUncertaintySet(path);
  ASSERT_EQ(set.corners.size(), 3u);
  EXPECT_FALSE(set.corners[0].AsShipped());
  EXPECT_TRUE(set.corners[1].AsShipped());
  EXPECT_FALSE(set.corners[2].AsShipped());
  const Scenario s = LoadScenario(Data("scenarios/jturn_slippery.json"));
  const Scenario shipped = ApplyCorner(s, set.corners[1]);
  EXPECT_EQ(shipped.plant_factors, s.plant_factors);
  EXPECT_DOUBLE_EQ(shipped.Plant().mass_kg, 1.1 * 1280.0);  // the scenario's +10 %
  EXPECT_DOUBLE_EQ(shipped.friction.mu, s.friction.mu);
  const Scenario icier = ApplyCorner(s, set.corners[2]);
  EXPECT_DOUBLE_EQ(icier.Plant().yaw_inertia_kgm2, s.Plant().yaw_inertia_kgm2);
  EXPECT_NEAR(icier.friction.mu, s.friction.mu - 0.1, 1e-12);
  const auto ranges = set.FactorRanges();
  ASSERT_EQ(ranges.size(), 1u);
  EXPECT_EQ(ranges.at("mass_kg"), std::make_pair(1.2, 1.2));

  const std::string bad = testing::TempDir() + "/bad_scenario_corner.json";
  std::ofstream(bad) << R"({"name": "bad", "corners": [
      {"name": "ok", "plant_factors": {}}, {"name": "typo", "plant_factors": "shipped"}]})";
  const std::string message = test::ErrorOf([&] { LoadUncertaintySet(bad); });
  EXPECT_TRUE(test::Contains(message, bad));
  EXPECT_TRUE(test::Contains(message, "corners[1].plant_factors"));
  EXPECT_TRUE(test::Contains(message, "scenario"));
}

TEST(Uncertainty, TheShippedSetWithTheShippedPlantIsTheEightCornersAndOne) {
  const UncertaintySet eight = LoadUncertaintySet(Data("uncertainty/paper_corners.json"));
  const UncertaintySet nine =
      LoadUncertaintySet(Data("uncertainty/paper_corners_and_shipped.json"));
  ASSERT_EQ(nine.corners.size(), 9u);
  for (size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(nine.corners[i].name, eight.corners[i].name);
    EXPECT_EQ(nine.corners[i].plant_factors, eight.corners[i].plant_factors);
    EXPECT_EQ(nine.corners[i].friction_offset, eight.corners[i].friction_offset);
  }
  EXPECT_TRUE(nine.corners[8].AsShipped());
  EXPECT_EQ(nine.FactorRanges(), eight.FactorRanges());
}

}  // namespace
}  // namespace yawlab
