// The gain search (tuning/tune.h) on a small problem: it improves a bad start, is reproducible,
// exports a file that reproduces its cost, and stops cleanly keeping its best.
#include "tuning/tune.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "control/io/controller_io.h"
#include "sim/io/scenario_io.h"

namespace yawlab {
namespace {

std::string Data(const std::string& rel) { return std::string(YAWLAB_DATA_DIR) + "/" + rel; }

CostFunction SmallProblem(int jobs) {
  Scenario s = LoadScenario(Data("scenarios/jturn_slippery.json"));
  s.duration_s = 4.0;
  Scenario d = LoadScenario(Data("scenarios/dlc_gravel.json"));
  d.duration_s = 5.0;
  return CostFunction({s, d}, NominalOnly(), CostWeights(), jobs);
}

ControllerSpec BadStart() {
  ControllerSpec spec = LoadControllerSpec(Data("controllers/msmc_paper_tuned.json"));
  spec.msmc.k2_radps2 = 0.3;  // far too weak a yaw-rate loop
  spec.msmc.phi2_radps = 0.2;
  return spec;
}

TuneOptions SmallOptions(const std::string& out) {
  TuneOptions o;
  o.global_algorithm = "GN_ISRES";
  o.local_algorithm = "LN_BOBYQA";
  o.max_evaluations = 40;
  o.seed = 7;
  o.progress = false;
  o.out_file = out;
  o.variables = {{"upper_layer.k2_radps2", 0.1, 50.0, true},
                 {"upper_layer.phi2_radps", 1e-3, 0.3, true}};
  return o;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Tune, ImprovesADeliberatelyBadStartAndTheExportReproducesItsCost) {
  const std::string out = testing::TempDir() + "/tune_improves.json";
  const CostFunction cost = SmallProblem(2);
  const TuneResult r = Tune(BadStart(), cost, SmallOptions(out), nullptr);
  EXPECT_TRUE(r.best_feasible);
  EXPECT_LT(r.best_cost.total, 0.7 * r.start_cost.total);
  EXPECT_LE(r.evaluations, 40);
  // The exported file is a controller file whose re-run gives exactly the reported cost.
  const ControllerSpec loaded = LoadControllerSpec(out);
  EXPECT_EQ(loaded.msmc.k2_radps2, r.best.msmc.k2_radps2);
  const CostTerms again = cost.Evaluate(loaded);
  EXPECT_EQ(again.total, r.best_cost.total);
  EXPECT_EQ(loaded.provenance["cost_after"]["total"].get<double>(), r.best_cost.total);
  EXPECT_EQ(loaded.provenance["evaluations"].get<int>(), r.evaluations);
  EXPECT_EQ(loaded.provenance["seed"].get<unsigned>(), 7u);
}

TEST(Tune, SameSeedSameResultWhateverTheThreadCount) {
  const std::string a = testing::TempDir() + "/tune_a.json";
  const std::string b = testing::TempDir() + "/tune_b.json";
  const TuneResult ra = Tune(BadStart(), SmallProblem(1), SmallOptions(a), nullptr);
  const TuneResult rb = Tune(BadStart(), SmallProblem(2), SmallOptions(b), nullptr);
  EXPECT_EQ(ra.best_cost.total, rb.best_cost.total);
  EXPECT_EQ(ra.best.msmc.k2_radps2, rb.best.msmc.k2_radps2);
  EXPECT_EQ(ra.best.msmc.phi2_radps, rb.best.msmc.phi2_radps);
  EXPECT_EQ(ra.evaluations, rb.evaluations);
}

TEST(Tune, AStopRequestEndsTheSearchAndLeavesACompleteFileWithTheBest) {
  const std::string out = testing::TempDir() + "/tune_stop.json";
  std::remove(out.c_str());
  std::atomic<bool> stop{false};
  TuneOptions o = SmallOptions(out);
  o.max_evaluations = 100000;
  int calls = 0;
  // Stop after a few evaluations, from inside the search, as a signal handler would.
  o.gain_bounds = [&](const ControllerSpec&) {
    if (++calls > 12) stop.store(true);
    return std::vector<std::pair<std::string, double>>();
  };
  const TuneResult r = Tune(BadStart(), SmallProblem(2), o, &stop);
  EXPECT_EQ(r.stop_reason, "interrupted");
  EXPECT_LT(r.evaluations, 20);
  const ControllerSpec loaded = LoadControllerSpec(out);
  EXPECT_EQ(loaded.msmc.k2_radps2, r.best.msmc.k2_radps2);
  EXPECT_EQ(loaded.provenance["stop_reason"].get<std::string>(), "interrupted");
}

TEST(Tune, AnExceptionInsideTheObjectiveIsRecordedNotLost) {
  const std::string out = testing::TempDir() + "/tune_error.json";
  TuneOptions o = SmallOptions(out);
  int calls = 0;
  o.gain_bounds = [&](const ControllerSpec&) -> std::vector<std::pair<std::string, double>> {
    if (++calls > 5) throw std::runtime_error("verifier exploded");
    return {};
  };
  const TuneResult r = Tune(BadStart(), SmallProblem(1), o, nullptr);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0], "verifier exploded");
  EXPECT_EQ(r.stop_reason, "error in the objective");
  EXPECT_NE(ReadFile(out).find("verifier exploded"), std::string::npos);  // in the provenance
}

TEST(Tune, BadAlgorithmNamesAndVariablesAreInputErrors) {
  TuneOptions o = SmallOptions("");
  o.global_algorithm = "GN_NOPE";
  EXPECT_THROW(Tune(BadStart(), SmallProblem(1), o, nullptr), std::runtime_error);
  o = SmallOptions("");
  o.variables = {{"upper_layer.k9", 0.1, 1.0, false}};
  EXPECT_THROW(Tune(BadStart(), SmallProblem(1), o, nullptr), std::runtime_error);
}

}  // namespace
}  // namespace yawlab
