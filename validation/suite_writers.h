// The outputs of `yawlab suite` (validation/suite.h RunSuite, written on the root rank only): the
// CSV tables and traces (suite_csv.cc), the plots (suite_plots.cc), report.md
// (suite_markdown.cc) and suite_summary.json (suite_json.cc, SuiteSummaryJson). The layout under
// the output folder is suite.h's. Internal to the suite.
#pragma once

#include <string>
#include <vector>

#include "validation/iso3888.h"
#include "validation/plot.h"
#include "validation/suite.h"
#include "validation/suite_stages.h"

namespace yawlab {

// The ISO 3888 geometry of the base plant: the body the cones are judged against and the tracks,
// [0] ISO 3888-1, [1] ISO 3888-2.
struct LaneChangeLayout {
  VehicleParamsd plant;
  BodyGeometry body;
  std::vector<Track> tracks;
};
LaneChangeLayout MakeLaneChangeLayout(const Scenario& base, const LaneChangeConfig& config);

// Calls fn(c, s, part) on every controller c's ISO 3888 search s, in the order of every table and
// plot: part (0: ISO 3888-1, 1: ISO 3888-2), then friction (n_mu of them), then controller.
template <class F>
void ForEachLaneChangeSearch(const SuiteResult& result, size_t n_mu, F&& fn) {
  for (size_t part = 0; part < 2; ++part) {
    for (size_t mi = 0; mi < n_mu; ++mi) {
      for (const SuiteControllerResult& c : result.controllers) {
        fn(c, c.lane_change[part * n_mu + mi], part);
      }
    }
  }
}

// ---- Names shared by the writers ----

const char* PartTag(Iso3888Part part);    // "iso3888_1", "iso3888_2"
const char* PartShort(Iso3888Part part);  // "ISO 3888-1", "ISO 3888-2"
std::string Cones(int n);                 // "1 cone", "2 cones"
// The highest entry speed passed, as the tables print it: ">= max", "< min" or the speed (km/h).
std::string SpeedText(const SpeedSearch& s, const LaneChangeConfig& c);
// Where each CSV file lives that a plot draws: dir is OUT/fmvss126, OUT/iso3888 or OUT/iso7401.
std::string SwdPlotDataPath(const std::string& dir, const std::string& label, int direction);
std::string SwdTracePath(const std::string& dir, const std::string& label, const SwdRun& run);
std::string ConesPath(const std::string& dir, Iso3888Part part);
std::string LaneChangeStem(const SpeedSearch& s, const std::string& label);
std::string LaneChangePathCsv(const std::string& dir, const std::string& stem,
                              const LaneChangeRun& run);
std::string StepTracePath(const std::string& dir, const std::string& label);
std::string RampTracePath(const std::string& dir, const std::string& label);

// ---- CSV: each writes its standard's tables and kept traces (creating their folders), adding
// every file to *files in the order written. ----

void WriteFmvss126Csv(const SuiteResult& result, const std::string& dir,
                      std::vector<std::string>* files);
void WriteIso3888Csv(const SuiteResult& result, const SuiteOptions& options,
                     const LaneChangeLayout& layout, const std::string& dir,
                     std::vector<std::string>* files);
void WriteIso7401Csv(const SuiteResult& result, const std::string& dir,
                     std::vector<std::string>* files);

// ---- Plots ----

struct PlotJob {
  PlotSpec spec;
  std::string path;  // the PNG
};
struct SuitePlots {
  std::vector<PlotJob> jobs;  // every plot, in the order drawn
  // Each report section's plots, in the order it links them.
  std::vector<std::string> fmvss126, iso3888, iso7401;
};
// The plots of the results (their CSV files are the writers' above).
SuitePlots MakeSuitePlots(const SuiteResult& result, const SuiteOptions& options,
                          const LaneChangeLayout& layout);
// Draws `plots` over `jobs` threads: the drawn ones are added to result->files, the errors of the
// others to result->warnings.
void DrawPlots(const std::vector<PlotJob>& plots, int jobs, SuiteResult* result);

// ---- report.md ----

std::string SuiteMarkdown(const SuiteResult& result, const SuiteOptions& options,
                          const SuiteInputs& inputs, const LaneChangeLayout& layout,
                          const SuitePlots& plots);

}  // namespace yawlab
