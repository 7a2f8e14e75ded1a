// yawlab montecarlo (validation/montecarlo.h) through the command: the same bytes for one thread
// and two, the worst samples reproduced by yawlab simulate, faults counted, bad files named, and
// Ctrl-C writing the finished samples.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "tests/run_yawlab.h"
#include "tests/test_support.h"

namespace yawlab {
namespace {

using test::Files;
using test::RunAndCollect;
using test::RunYawlab;
using test::Slurp;

const char kSmall[] =
    "montecarlo --controller data/controllers/msmc_default.json --scenarios "
    "data/scenarios/jturn_slippery.json --uncertainty data/uncertainty/paper_montecarlo.json "
    "--samples 24 --seed 5 --quiet --out mc";

TEST(MonteCarlo, OneThreadAndTwoWriteTheSameBytesPlotsIncluded) {
  const std::string dir = test::ScratchWithData("mc_jobs");
  const Files one = RunAndCollect(dir, std::string(kSmall) + " --jobs 1", "mc");
  const Files two = RunAndCollect(dir, std::string(kSmall) + " --jobs 2", "mc");
  test::ExpectSameBytes(one, two);
  EXPECT_EQ(one.count("montecarlo.json"), 1u);
  EXPECT_EQ(one.count("samples.csv"), 1u);
  EXPECT_EQ(one.count("worst/jturn_slippery_top5_sample" +
                      std::to_string(nlohmann::json::parse(one.at(
                          "montecarlo.json"))["scenarios"][0]["worst"][4]["sample"]
                                         .get<int>()) +
                      ".json"),
            1u);
  EXPECT_EQ(one.count("plots/jturn_slippery_hist_peak_abs_beta_rad.png"), 1u);
  EXPECT_EQ(one.count("plots/jturn_slippery_peak_beta_vs_mu_offset.png"), 1u);
  const nlohmann::json j = nlohmann::json::parse(one.at("montecarlo.json"));
  EXPECT_EQ(j["samples_finished"], 24);
  EXPECT_EQ(j["interrupted"], false);
  EXPECT_EQ(j["scenarios"][0]["runs"], 24);
}

TEST(MonteCarlo, SimulateReproducesTheWorstSamplesExactly) {
  const std::string dir = test::ScratchWithData("mc_worst");
  const test::YawlabRun run = RunYawlab(std::string(kSmall) + " --no-plots --jobs 2", dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(Slurp(dir + "/mc/montecarlo.json"));
  const nlohmann::json& worst = j["scenarios"][0]["worst"];
  ASSERT_EQ(worst.size(), 5u);
  for (int k : {0, 4}) {
    const std::string file = "mc/" + worst[k]["file"].get<std::string>();
    const test::YawlabRun sim = RunYawlab(
        "simulate --scenario " + file + " --controller data/controllers/msmc_default.json --out s",
        dir);
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
    const nlohmann::json m = nlohmann::json::parse(Slurp(dir + "/s/metrics.json"));
    EXPECT_EQ(m["metrics"]["peak_abs_beta_rad"].get<double>(),
              worst[k]["peak_abs_beta_rad"].get<double>())
        << file;
  }
  EXPECT_GE(worst[0]["peak_abs_beta_rad"].get<double>(),
            worst[4]["peak_abs_beta_rad"].get<double>());
  EXPECT_EQ(worst[0]["peak_abs_beta_rad"].get<double>(),
            j["scenarios"][0]["metrics"]["peak_abs_beta_rad"]["max"].get<double>());
  // Another seed draws other samples.
  const test::YawlabRun other =
      RunYawlab("montecarlo --samples 24 --seed 6 --quiet --no-plots --jobs 2 --out mc6", dir);
  ASSERT_EQ(other.exit_code, 0) << other.err;
  EXPECT_NE(Slurp(dir + "/mc6/samples.csv"), Slurp(dir + "/mc/samples.csv"));
}

TEST(MonteCarlo, ImpossibleSamplesAreCountedNeverNaN) {
  const std::string dir = test::ScratchWithData("mc_faults");
  std::ofstream(dir + "/heavy_body.json") << R"({"name": "heavy_body", "distributions": [
      {"name": "sprung", "keys": ["plant_factors.sprung_mass_kg"], "type": "uniform",
       "min": 1.0, "max": 1.3}]})";
  const test::YawlabRun run = RunYawlab(
      "montecarlo --scenarios data/scenarios/jturn_slippery.json,data/scenarios/dlc_gravel.json "
      "--uncertainty heavy_body.json --samples 30 --no-plots --quiet --jobs 2 --out mc",
      dir);
  EXPECT_EQ(run.exit_code, 1) << run.err;  // faults are counted, and said by the exit code
  const std::string text = Slurp(dir + "/mc/montecarlo.json");
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(text);
  ASSERT_EQ(j["scenarios"].size(), 2u);
  const nlohmann::json& s = j["scenarios"][0];
  EXPECT_GT(s["status_counts"]["invalid"].get<int>(), 0);
  EXPECT_EQ(s["faults"], s["status_counts"]["invalid"]);
  EXPECT_EQ(s["scored_runs"].get<int>() + s["faults"].get<int>(), 30);
  EXPECT_TRUE(test::Contains(Slurp(dir + "/mc/samples.csv"), ",invalid,"));
}

TEST(MonteCarlo, ABadUncertaintyFileExitsTwoNamingTheFileAndTheKey) {
  const std::string dir = test::ScratchWithData("mc_bad");
  std::ofstream(dir + "/bad.json") << R"({"name": "bad", "distributions": [
      {"name": "mu", "keys": ["road.friction_offset"], "type": "normal", "mean": 0,
       "sigma": -0.05, "min": -0.1, "max": 0.1}]})";
  const test::YawlabRun run =
      RunYawlab("montecarlo --uncertainty bad.json --samples 5 --quiet --out mc", dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_TRUE(test::Contains(run.err, "bad.json: key 'distributions[0].sigma'")) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/mc/montecarlo.json"));
}

// SIGINT while it runs: the finished samples are written, marked interrupted; exit code 1.
TEST(MonteCarlo, CtrlCWritesTheFinishedSamplesMarkedInterrupted) {
  const std::string dir = test::ScratchWithData("mc_interrupt");
  const std::string err = dir + "/stderr";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(99);
    if (freopen(err.c_str(), "w", stderr) == nullptr ||
        freopen("/dev/null", "w", stdout) == nullptr)
      _exit(98);
    execl(YAWLAB_BINARY, YAWLAB_BINARY, "montecarlo", "--samples", "1000000", "--jobs", "2",
          "--no-plots", "--out", "mc", static_cast<char*>(nullptr));
    _exit(97);
  }
  // Wait for the first progress line (the Ctrl-C handler is in place by then).
  const auto start = std::chrono::steady_clock::now();
  while (Slurp(err).find("ETA") == std::string::npos &&
         std::chrono::steady_clock::now() - start < std::chrono::seconds(60)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << Slurp(err);
  EXPECT_EQ(WEXITSTATUS(status), 1) << Slurp(err);
  const nlohmann::json j = nlohmann::json::parse(Slurp(dir + "/mc/montecarlo.json"));
  EXPECT_EQ(j["interrupted"], true);
  const int finished = j["samples_finished"].get<int>();
  EXPECT_GT(finished, 0);
  EXPECT_LT(finished, 1000000);
  EXPECT_EQ(j["scenarios"][0]["runs"].get<int>(), finished);
}

}  // namespace
}  // namespace yawlab
