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
#include <map>
#include <nlohmann/json.hpp>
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

std::vector<std::vector<std::string>> CsvRows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

// The column of `name` in a CSV header row.
size_t Column(const std::vector<std::string>& header, const std::string& name) {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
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

  // suite_summary.json says what the tables say.
  const nlohmann::json summary = nlohmann::json::parse(Slurp(two + "/suite_summary.json"));
  EXPECT_EQ(summary.at("format"), "yawlab suite summary 1");
  const nlohmann::json& controllers = summary.at("controllers");
  ASSERT_EQ(controllers.size(), 2u);
  EXPECT_EQ(controllers[0].at("controller"), "none");
  EXPECT_EQ(controllers[1].at("controller"), "msmc_default");
  const auto run_rows = CsvRows(runs);
  const auto& rh = run_rows.front();
  for (const nlohmann::json& c : controllers) {
    const std::string label = c.at("controller");
    const nlohmann::json& f = c.at("fmvss126");
    int n = 0, pass = 0;
    std::vector<const std::vector<std::string>*> mine;
    for (const auto& row : run_rows) {
      if (row.size() < rh.size() - 1 || row[0] != label) continue;
      ++n;
      pass += row[Column(rh, "verdict")] == "PASS";
      mine.push_back(&row);
    }
    EXPECT_EQ(f.at("runs").get<int>(), n) << label;
    EXPECT_EQ(f.at("passed").get<int>(), pass) << label;
    EXPECT_NEAR(f.at("a_deg").get<double>(), std::stod((*mine.front())[Column(rh, "a_deg")]), 1e-9);
    const bool compliant = f.at("compliant");
    EXPECT_EQ(f.at("first_failure").is_null(), compliant) << label;
    // The report's verdict agrees.
    const size_t row =
        report.find("\n| " + label + " | ", report.find("| verdict | first failure |"));
    ASSERT_NE(row, std::string::npos) << label;
    EXPECT_NE(report.substr(row, 120).find(compliant ? "**COMPLIANT**" : "**NOT COMPLIANT**"),
              std::string::npos)
        << label;
    if (!compliant && !f.at("first_failure").at("direction").is_null()) {
      // The first failure is a FAIL row of the CSV, and every run before it in the series passed.
      const nlohmann::json& first = f.at("first_failure");
      EXPECT_FALSE(first.at("reason").get<std::string>().empty());
      bool seen = false;
      for (const auto* r : mine) {
        const double amplitude = std::stod((*r)[Column(rh, "amplitude_sw_deg")]);
        const bool is_first = (*r)[Column(rh, "direction")] == first.at("direction") &&
                              std::abs(amplitude - first.at("amplitude_deg").get<double>()) < 1e-6;
        if (is_first) {
          EXPECT_EQ((*r)[Column(rh, "verdict")], "FAIL") << label;
          seen = true;
          break;
        }
        EXPECT_EQ((*r)[Column(rh, "verdict")], "PASS") << label << " before the first failure";
      }
      EXPECT_TRUE(seen) << label;
    }
    if (compliant) {
      EXPECT_EQ(pass, n) << label;
    }
  }
  // The uncontrolled paper car fails FMVSS 126 (its yaw rate hangs at 2A-6A).
  EXPECT_FALSE(controllers[0].at("fmvss126").at("compliant").get<bool>());

  // ISO 3888: the same highest speeds as iso3888_searches.csv (empty cell = null).
  const auto searches = CsvRows(Slurp(two + "/iso3888/iso3888_searches.csv"));
  int matched = 0;
  for (size_t i = 1; i < searches.size(); ++i) {
    const auto& s = searches[i];
    const std::string& test = s[0];
    for (const nlohmann::json& c : controllers) {
      if (c.at("controller") != s[2]) continue;
      for (const nlohmann::json& e : c.at(test)) {
        if (std::abs(e.at("mu").get<double>() - std::stod(s[1])) > 1e-9) continue;
        if (s[3].empty()) {
          EXPECT_TRUE(e.at("highest_passed_kmh").is_null()) << test << " " << s[2];
        } else {
          EXPECT_DOUBLE_EQ(e.at("highest_passed_kmh").get<double>(), std::stod(s[3]));
        }
        EXPECT_EQ(e.at("passed_at_max").get<bool>(), s[4] == "1");
        ++matched;
      }
    }
  }
  EXPECT_EQ(matched, 8);  // 2 tests x 2 frictions x 2 controllers

  // ISO 7401 and ISO 4138 as in their CSVs; the paper's spun flags as in comparison.csv.
  const auto step = CsvRows(Slurp(two + "/iso7401/iso7401_step.csv"));
  const auto paper = CsvRows(Slurp(two + "/paper/comparison.csv"));
  for (const nlohmann::json& c : controllers) {
    for (size_t i = 1; i < step.size(); ++i) {
      if (step[i][0] != c.at("controller")) continue;
      EXPECT_NEAR(c.at("iso7401").at("yaw_rate_gain_per_s").get<double>(),
                  std::stod(step[i][Column(step[0], "yaw_rate_gain_per_s")]), 1e-9);
    }
    ASSERT_EQ(c.at("paper").size(), 3u);
    for (const nlohmann::json& p : c.at("paper")) {
      bool found = false;
      for (size_t i = 1; i < paper.size(); ++i) {
        if (paper[i][0] != p.at("scenario") || paper[i][1] != c.at("controller")) continue;
        found = true;
        EXPECT_EQ(p.at("spun").get<bool>(), paper[i][Column(paper[0], "verdict")] == "spun");
        EXPECT_NEAR(p.at("peak_abs_beta_rad").get<double>(),
                    std::stod(paper[i][Column(paper[0], "peak_abs_beta_rad")]), 1e-9);
      }
      EXPECT_TRUE(found) << p.at("scenario");
    }
    EXPECT_TRUE(c.at("iso4138").at("understeer_gradient_right_deg_per_g").is_number());
  }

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
