// Plots (validation/plot.h): distinct colours for any number of series, and yaw_rate.png draws each
// run's own reference in that run's colour (it drew the first run's reference for every run).
#include "validation/plot.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

namespace yawlab {
namespace {

// "#rrggbb" in lower-case hex. (Plain code, not <regex>: g++ 12's <regex> warns
// -Wmaybe-uninitialized at -O2 under the sanitizers, which -Werror makes fatal.)
bool IsHexColour(const std::string& s) {
  if (s.size() != 7 || s[0] != '#') return false;
  for (size_t i = 1; i < s.size(); ++i) {
    if (!((s[i] >= '0' && s[i] <= '9') || (s[i] >= 'a' && s[i] <= 'f'))) return false;
  }
  return true;
}

TEST(PlotColours, AnyNumberOfSeriesGetsDistinctColours) {
  for (size_t n : {1, 2, 8, 9, 12, 30, 64, 300}) {
    const std::vector<std::string> c = SeriesColours(n);
    ASSERT_EQ(c.size(), n);
    EXPECT_EQ(std::set<std::string>(c.begin(), c.end()).size(), n) << n << " series";
    for (const std::string& s : c) EXPECT_TRUE(IsHexColour(s)) << s;
  }
  // Up to eight: the same Set1 colours in the same order, whatever the count.
  const std::vector<std::string> eight = SeriesColours(8);
  const std::vector<std::string> three = SeriesColours(3);
  EXPECT_EQ(three, std::vector<std::string>(eight.begin(), eight.begin() + 3));
  EXPECT_EQ(eight.front(), "#e41a1c");
}

// The script defines a line type per series: twelve series, twelve colours, none repeated (the
// old script cycled eight).
TEST(PlotColours, TheScriptDefinesOneColourPerSeries) {
  PlotSpec spec;
  for (int i = 0; i < 12; ++i) spec.series.push_back({"a.csv", "t_s", "y", std::to_string(i)});
  const std::string script = PlotScript(spec, "out.png");
  EXPECT_NE(script.find("set linetype cycle 12\n"), std::string::npos);
  // Lines "set linetype N lc rgb '#rrggbb'".
  std::set<std::string> colours;
  int count = 0;
  const std::string head = "set linetype ", mid = " lc rgb '";
  for (size_t at = script.find(head); at != std::string::npos; at = script.find(head, at + 1)) {
    const size_t colour = script.find(mid, at);
    const size_t eol = script.find('\n', at);
    if (colour == std::string::npos || colour > eol) continue;  // "set linetype cycle N"
    const std::string c = script.substr(colour + mid.size(), 7);
    if (!IsHexColour(c)) continue;
    colours.insert(c);
    ++count;
  }
  EXPECT_EQ(count, 12);
  EXPECT_EQ(colours.size(), 12u);
  // Fewer series keep the eight Set1 line types.
  spec.series.resize(2);
  EXPECT_NE(PlotScript(spec, "out.png").find("set linetype cycle 8\n"), std::string::npos);
}

std::string ColourOf(const PlotSeries& s) {
  const size_t at = s.style.find("lc rgb '");
  return at == std::string::npos ? "" : s.style.substr(at + 8, 7);
}

TEST(PlotYawRate, EachRunIsDrawnAgainstItsOwnReferenceInItsOwnColour) {
  const std::vector<std::pair<std::string, std::string>> traces = {
      {"none", "none/trace.csv"}, {"mac", "mac/trace.csv"}, {"msmc", "msmc/trace.csv"}};
  const std::vector<PlotSeries> s = YawRateSeries(traces);
  ASSERT_EQ(s.size(), 6u);
  std::set<std::string> run_colours;
  for (size_t i = 0; i < traces.size(); ++i) {
    const PlotSeries& run = s[2 * i];
    const PlotSeries& ref = s[2 * i + 1];
    EXPECT_EQ(run.csv_file, traces[i].second);
    EXPECT_EQ(run.y_column, "yaw_rate_radps");
    EXPECT_EQ(ref.csv_file, traces[i].second) << "the reference of " << traces[i].first;
    EXPECT_EQ(ref.y_column, "yaw_rate_ref_radps");
    EXPECT_NE(ref.label.find(traces[i].first), std::string::npos) << ref.label;
    EXPECT_NE(ref.style.find("dt 2"), std::string::npos) << ref.style;  // dashed
    EXPECT_EQ(run.style.find("dt "), std::string::npos) << run.style;   // solid
    ASSERT_FALSE(ColourOf(run).empty()) << run.style;
    EXPECT_EQ(ColourOf(ref), ColourOf(run));
    run_colours.insert(ColourOf(run));
  }
  EXPECT_EQ(run_colours.size(), traces.size());
}

// gnuplot accepts the styles: ten runs with their references render (skipped without gnuplot).
TEST(PlotYawRate, TenRunsWithTheirReferencesRender) {
  if (std::system("gnuplot --version >/dev/null 2>&1") != 0) GTEST_SKIP() << "no gnuplot";
  const std::string dir = ::testing::TempDir() + "yawlab_plot_test_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  std::vector<std::pair<std::string, std::string>> traces;
  for (int k = 0; k < 10; ++k) {
    const std::string csv = dir + "/run" + std::to_string(k) + ".csv";
    std::ofstream out(csv);
    out << "t_s,yaw_rate_radps,yaw_rate_ref_radps\n";
    for (int i = 0; i <= 20; ++i)
      out << 0.1 * i << "," << 0.01 * k * i << "," << 0.012 * k * i << "\n";
    traces.emplace_back("run " + std::to_string(k), csv);
  }
  PlotSpec spec;
  spec.title = "ten runs";
  spec.series = YawRateSeries(traces);
  std::string error;
  EXPECT_TRUE(RenderPlot(spec, dir + "/yaw_rate.png", &error)) << error;
  EXPECT_GT(std::filesystem::file_size(dir + "/yaw_rate.png"), 1000u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace yawlab
