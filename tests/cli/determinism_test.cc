// Same inputs and seed, same bytes out: each command twice, and tune and suite with one thread and
// with two. Both runs of a pair use the identical command line in the same folder (outputs that
// name their own path, such as a report's "reproduce with" line, then match too); the first run's
// output is read and removed before the second starts. Every file of the output folder is compared,
// plots included.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

#include "tests/run_yawlab.h"

namespace yawlab {
namespace {

using test::ExpectSameBytes;
using test::Files;
using test::Names;
using test::RunAndCollect;
using test::RunYawlab;
using test::Slurp;
using test::YawlabRun;
// The same command twice: the same files, bytes and stdout. Returns the first run's files.
Files RunTwiceExpectingTheSameBytes(const std::string& dir, const std::string& args,
                                    const std::string& out) {
  std::string first, second;
  const Files a = RunAndCollect(dir, args, out, &first);
  const Files b = RunAndCollect(dir, args, out, &second);
  ExpectSameBytes(a, b);
  EXPECT_EQ(first, second) << args;
  return a;
}

size_t CountEnding(const Files& files, const std::string& suffix) {
  size_t n = 0;
  for (const auto& [name, bytes] : files) {
    n += name.size() >= suffix.size() &&
         name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
  }
  return n;
}

TEST(Determinism, SimulateTwiceWritesTheSameBytes) {
  const std::string dir = test::ScratchWithData("det_simulate");
  const std::string args =
      "simulate --scenario data/scenarios/dlc_gravel.json --controller "
      "data/controllers/msmc_default.json --out run";
  const Files a = RunTwiceExpectingTheSameBytes(dir, args, "run");
  ASSERT_EQ(Names(a), "metrics.json trace.csv ");
  EXPECT_GT(a.at("trace.csv").size(), 10000u);
}

TEST(Determinism, CompareTwiceWritesTheSameBytesPlotsIncluded) {
  const std::string dir = test::ScratchWithData("det_compare");
  const std::string args =
      "compare --scenarios data/scenarios/jturn_slippery.json,data/scenarios/dlc_gravel.json "
      "--controllers none,data/controllers/mac_default.json,data/controllers/msmc_default.json "
      "--out cmp";
  const Files a = RunTwiceExpectingTheSameBytes(dir, args, "cmp");
  EXPECT_EQ(CountEnding(a, "/trace.csv"), 6u);  // 2 scenarios x 3 controllers
  EXPECT_EQ(a.count("comparison.csv"), 1u);
}

TEST(Determinism, FitTwiceWritesTheSameBytes) {
  const std::string dir = test::ScratchWithData("det_fit");
  const std::string args =
      "fit --trace data/traces/chirp_20mps_limit.csv --free "
      "cornering_stiffness_N_per_rad,friction_coefficient,yaw_inertia_kgm2 --out fit/fitted.json "
      "--report fit/report";  // the timings go to stderr
  const Files a = RunTwiceExpectingTheSameBytes(dir, args, "fit");
  EXPECT_EQ(a.count("fitted.json"), 1u);
  EXPECT_EQ(a.count("report/fit.json"), 1u);
}

// The tuned file depends on the seed and on nothing else: not on the thread count (each
// evaluation's runs are summed in a fixed order), not on the machine's speed (no wall time in it).
TEST(Determinism, TuneWritesTheSameBytesWithOneThreadAndWithTwo) {
  const std::string dir = test::ScratchWithData("det_tune");
  const auto tune = [&](int jobs, int seed) {
    return RunAndCollect(
        dir,
        "tune --controller data/controllers/msmc_start.json --scenarios "
        "data/scenarios/jturn_slippery.json,data/scenarios/dlc_gravel.json --uncertainty none "
        "--max-evals 40 --quiet --seed " +
            std::to_string(seed) + " --jobs " + std::to_string(jobs) + " --out tuned.json",
        "tuned.json");
  };
  const Files one = tune(1, 3), two = tune(2, 3), again = tune(2, 3);
  ExpectSameBytes(one, two);
  ExpectSameBytes(two, again);
  ASSERT_EQ(Names(one), "tuned.json ");
  const std::string& text = one.at("tuned.json");
  EXPECT_NE(text.find("\"evaluations\": 40"), std::string::npos) << text;
  EXPECT_EQ(text.find("wall_time"), std::string::npos);
  EXPECT_EQ(text.find("--jobs"), std::string::npos);
  // ... and the comparison can fail: another seed searches elsewhere.
  EXPECT_NE(tune(2, 4).at("tuned.json"), text);
}

TEST(Determinism, SuiteWritesTheSameBytesWithOneThreadAndWithTwoPlotsIncluded) {
  const std::string dir = test::ScratchWithData("det_suite");
  const auto suite = [&](int jobs) {
    return RunAndCollect(dir,
                         "suite --controller data/controllers/msmc_default.json --jobs " +
                             std::to_string(jobs) + " --out suite",
                         "suite");
  };
  const Files one = suite(1), two = suite(2);
  ExpectSameBytes(one, two);
  EXPECT_EQ(one.count("report.md"), 1u);
  // The machine-readable summary is one of the files compared.
  ASSERT_EQ(one.count("suite_summary.json"), 1u);
  EXPECT_NE(one.at("suite_summary.json").find("\"compliant\""), std::string::npos);
  EXPECT_GT(one.size(), 20u);
}

}  // namespace
}  // namespace yawlab
