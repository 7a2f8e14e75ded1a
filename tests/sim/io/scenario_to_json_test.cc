// ScenarioToJson (sim/io/scenario_io.h): the written file reads back as the same scenario, bit
// for bit, for every shipped scenario and for a table steering profile.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "sim/io/scenario_io.h"
#include "sim/simulator.h"

namespace yawlab {
namespace {

// Writes `s` to `path` and reads it back.
Scenario RoundTrip(const Scenario& s, const std::string& path, const std::string& table = "") {
  std::ofstream(path) << ScenarioToJson(s, table).dump(2) << "\n";
  return LoadScenario(path);
}

void ExpectSameRun(const Scenario& a, const Scenario& b) {
  SimulationOptions o;
  o.record_trace = false;
  const SimulationResult ra = Simulate(a, nullptr, o), rb = Simulate(b, nullptr, o);
  EXPECT_EQ(ra.status, rb.status);
  EXPECT_EQ(ra.metrics.peak_abs_beta_rad, rb.metrics.peak_abs_beta_rad) << a.name;
  EXPECT_EQ(ra.metrics.yaw_rate_rms_error_radps, rb.metrics.yaw_rate_rms_error_radps) << a.name;
  EXPECT_EQ(ra.end_time_s, rb.end_time_s);
}

TEST(ScenarioToJson, EveryShippedScenarioReadsBackAsItself) {
  const std::string data = YAWLAB_DATA_DIR;
  int n = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(data + "/scenarios")) {
    if (entry.path().extension() != ".json") continue;
    Scenario s = LoadScenario(entry.path().string());
    s.sensors.yaw_rate_bias_radps = 0.003;  // and a sensors block
    s.sensors.ay_noise_mps2 = 0.05;
    s.sensors.seed = 12345;
    s.duration_s = std::min(s.duration_s, 3.0);
    const std::string path = testing::TempDir() + "/roundtrip_" + s.name + ".json";
    const Scenario back = RoundTrip(s, path);
    EXPECT_EQ(ScenarioToJson(back).dump(), ScenarioToJson(s).dump()) << s.name;
    EXPECT_EQ(back.sensors.seed, 12345u);
    ExpectSameRun(s, back);
    ++n;
  }
  EXPECT_GE(n, 4);
}

TEST(ScenarioToJson, ATableProfileRefersToItsCsv) {
  Scenario s = LoadScenario(std::string(YAWLAB_DATA_DIR) + "/scenarios/jturn_slippery.json");
  s.steering = SteeringProfile();
  s.steering.kind = SteeringProfile::Kind::kTable;
  s.steering.table_time_s = {0.0, 1.0, 1.3, 8.0};
  s.steering.table_steer_deg = {0.0, 0.0, 61.234567890123, 61.234567890123};
  const std::string dir = testing::TempDir();
  std::ofstream(dir + "/table_steer.csv") << SteeringTableCsv(s.steering);
  const Scenario back = RoundTrip(s, dir + "/table_scenario.json", "table_steer.csv");
  EXPECT_EQ(back.steering.table_steer_deg, s.steering.table_steer_deg);
  ExpectSameRun(s, back);
}

}  // namespace
}  // namespace yawlab
