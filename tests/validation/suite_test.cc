// `yawlab suite` (validation/suite.h, cli/suite_command.cc) end to end through the built binary:
// the report and its tables are written, they agree with each other, and bad usage exits with 2
// (the same bytes with one thread and with two: tests/cli/determinism_test.cc). Plots are left out
// (--no-plots) to keep the test fast; they go through the same writers as `yawlab compare`'s.
#include "validation/suite.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tests/run_yawlab.h"

namespace yawlab {
namespace {

using test::RunYawlab;
using test::Slurp;

std::string TempDir(const char* tag) {
  std::string dir = ::testing::TempDir() + "yawlab_suite_" + tag + "_" + std::to_string(getpid());
  std::system(("rm -rf '" + dir + "'").c_str());
  return dir;
}

int CountLines(const std::string& text, const std::string& needle) {
  int n = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) n += line.find(needle) != std::string::npos;
  return n;
}

TEST(Suite, WritesOneConsistentReport) {
  const std::string two = TempDir("j2");
  const std::string controller = std::string(YAWLAB_DATA_DIR) + "/controllers/msmc_default.json";
  ASSERT_EQ(
      RunYawlab("suite --controller " + controller + " --no-plots --jobs 2 --out " + two).exit_code,
      0);

  const std::string report = Slurp(two + "/report.md");
  ASSERT_FALSE(report.empty());
  for (const char* section :
       {"## 1. The paper's scenarios", "## 2. FMVSS 126", "## 3. ISO 3888-1", "## 4. ISO 7401",
        "yawlab suite --controller", "| none |", "| msmc_default |"}) {
    EXPECT_NE(report.find(section), std::string::npos) << section;
  }
  // The run table: a header and one row per run, both controllers, each PASS or FAIL, and the
  // report's summary counts agree with it.
  const std::string runs = Slurp(two + "/fmvss126/fmvss126_runs.csv");
  const int rows = CountLines(runs, ",left,") + CountLines(runs, ",right,");
  EXPECT_EQ(rows, CountLines(runs, ",PASS,") + CountLines(runs, ",FAIL,"));
  EXPECT_GE(rows, 2 * 2 * 11);  // at least 1.5A ... 6.5A both ways for both controllers
  for (const char* label : {"none", "msmc_default"}) {
    int n = 0, pass = 0;
    std::istringstream in(runs);
    for (std::string line; std::getline(in, line);) {
      if (line.rfind(std::string(label) + ",", 0) != 0) continue;
      ++n;
      pass += line.find(",PASS,") != std::string::npos;
    }
    EXPECT_GT(n, 0) << label;
    // The summary table: | label | A | runs | PASS | FAIL | ...
    const std::string counts = " | " + std::to_string(n) + " | " + std::to_string(pass) + " | " +
                               std::to_string(n - pass) + " | ";
    const size_t row =
        report.find("\n| " + std::string(label) + " | ", report.find("| PASS | FAIL |"));
    ASSERT_NE(row, std::string::npos) << label;
    EXPECT_NE(report.substr(row, 200).find(counts), std::string::npos) << label << counts;
  }
  EXPECT_NE(Slurp(two + "/iso3888/iso3888_searches.csv").find("iso3888_2"), std::string::npos);
  EXPECT_NE(Slurp(two + "/iso7401/iso7401_step.csv").find("msmc_default"), std::string::npos);
  EXPECT_NE(Slurp(two + "/paper/comparison.csv").find("jturn_slippery"), std::string::npos);

  // That the output is the same bytes with one thread: tests/cli/determinism_test.cc.
  std::system(("rm -rf '" + two + "'").c_str());
}

TEST(Suite, BadUsageExitsWithTwo) {
  EXPECT_EQ(RunYawlab("suite --help").exit_code, 0);
  EXPECT_EQ(RunYawlab("suite --jobs 0 --out " + TempDir("bad")).exit_code, 2);
  EXPECT_EQ(RunYawlab("suite --jobs two --out " + TempDir("bad")).exit_code, 2);
  EXPECT_EQ(RunYawlab("suite --frobnicate").exit_code, 2);
  EXPECT_EQ(RunYawlab("suite --controller /nonexistent/controller.json --out " + TempDir("bad"))
                .exit_code,
            2);
}

TEST(Suite, ParallelForRunsEveryIndexOnceAndRethrowsTheLowestFailure) {
  std::vector<int> hits(100, 0);
  ParallelFor(3, hits.size(), [&](size_t i) { hits[i] += 1; });
  for (int h : hits) EXPECT_EQ(h, 1);
  try {
    ParallelFor(2, 10, [](size_t i) {
      if (i == 7 || i == 3) throw std::runtime_error("task " + std::to_string(i));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "task 3");
  }
}

}  // namespace
}  // namespace yawlab
