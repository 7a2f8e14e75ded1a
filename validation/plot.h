// Plots through gnuplot (Debian's gnuplot-nox): one PNG per quantity, any number of series, each
// read by column name from a CSV trace. Written atomically (gnuplot renders to a temporary file
// that is renamed on success).
#pragma once

#include <string>
#include <vector>

#include "control/coordination.h"
#include "sim/scenario.h"

namespace yawlab {

struct PlotSeries {
  std::string csv_file;
  std::string x_column;
  std::string y_column;
  std::string label;
  double y_scale = 1.0;  // e.g. 180/pi to plot radians in degrees
  std::string style = "lines";
};

struct PlotSpec {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<PlotSeries> series;
  // Extra gnuplot commands placed before `plot` (e.g. the phase-plane stability boundary).
  std::vector<std::string> extra_commands;
};

// Renders `spec` to `png_path`. Returns false (and fills *error) when gnuplot is missing or fails;
// plots are an optional extra and never abort a run whose results are already written.
bool RenderPlot(const PlotSpec& spec, const std::string& png_path, std::string* error);

// The gnuplot script RenderPlot runs, drawing into `png_path`. It defines one line type per series
// (at least eight) with SeriesColours, so that series without an explicit colour never repeat one.
std::string PlotScript(const PlotSpec& spec, const std::string& png_path);

// `n` distinct colours ("#rrggbb"): the eight of ColorBrewer's Set1 for n <= 8, else n hues evenly
// spaced around the colour wheel (alternating in brightness so that neighbours differ more).
std::vector<std::string> SeriesColours(size_t n);

// The series of yaw_rate.png: each run's yaw rate (solid) and its own scoring reference (dashed),
// both in that run's colour (SeriesColours(traces.size())); `traces` are (label, csv path) pairs.
std::vector<PlotSeries> YawRateSeries(
    const std::vector<std::pair<std::string, std::string>>& traces);

// The standard figures of one or more runs overlaid (yaw rate vs each run's own reference, sideslip
// with its bounds, lateral acceleration, brake torques, AFS angle, chi/rho, the beta-beta_dot phase
// plane). `traces` are (label, csv path) pairs; `with_coordination` adds the chi/rho figure (no
// trace of an uncontrolled run has those columns). The phase plane draws the eq. 50 boundary
// chi = 1 of `boundary` (ScenarioPhasePlane). Returns the PNG paths written.
std::vector<std::string> RenderStandardPlots(
    const std::vector<std::pair<std::string, std::string>>& traces, const std::string& out_dir,
    const std::string& title_prefix, bool with_coordination, const PhasePlaneCoefficients& boundary,
    std::vector<std::string>* errors);

// The phase-plane boundary to draw for a scenario: the vehicle boundary of control/coordination.h
// for its nominal vehicle at its friction and speed at the start.
PhasePlaneCoefficients ScenarioPhasePlane(const Scenario& scenario);

}  // namespace yawlab
