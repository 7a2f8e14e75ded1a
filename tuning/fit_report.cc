// The fit's reports: fit.json, report.md, the summary on stdout, the curves CSV.
#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "model/io/csv.h"
#include "model/io/table.h"
#include "tuning/fit.h"
#include "tuning/fit_internal.h"
#include "tuning/fit_quality.h"

namespace yawlab {

using namespace fit_internal;  // NOLINT: the fit's shared helpers

// ---------------------------------------------------------------------------------------------
// Reports.

nlohmann::json FitResultJson(const FitResult& r) {
  using nlohmann::json;
  const auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json out;
  out["traces"] = json::array();
  for (size_t t = 0; t < r.trace_files.size(); ++t) {
    out["traces"].push_back({{"file", r.trace_files[t]},
                             {"mode", r.trace_modes[t]},
                             {"segments", r.trace_segments[t]},
                             {"rows", r.curves[t].t_s.size()}});
  }
  out["solved"] = r.solved;
  out["converged"] = r.converged;
  out["interrupted"] = r.interrupted;
  out["solver"] = {{"iterations", r.iterations},      {"initial_cost", num(r.initial_cost)},
                   {"final_cost", num(r.final_cost)}, {"residuals", r.num_residuals},
                   {"unknowns", r.num_unknowns},      {"termination", r.termination},
                   {"message", r.solver_message}};
  out["friction_coefficient"] = {{"value", num(r.friction_coefficient)}, {"free", r.friction_free}};
  out["rank_deficient"] = r.rank_deficient;
  out["reduced_chi_square"] = num(r.reduced_chi_square);
  out["covariance_scale"] = num(r.covariance_scale);
  out["parameters"] = json::array();
  for (const FitParameterReport& p : r.parameters) {
    out["parameters"].push_back({{"name", p.name},
                                 {"unit", p.unit},
                                 {"start", num(p.start)},
                                 {"estimate", num(p.estimate)},
                                 {"std_dev", num(p.std_dev)},
                                 {"lower", num(p.lower)},
                                 {"upper", num(p.upper)},
                                 {"at_bound", p.at_bound}});
  }
  json corr = json::array();
  for (const auto& row : r.correlation) {
    json jr = json::array();
    for (double v : row) jr.push_back(num(v));
    corr.push_back(jr);
  }
  out["correlation"] = corr;
  out["channels"] = json::array();
  for (const FitChannelReport& c : r.channels) {
    const auto q = [&](const FitQuality& x) {
      return json{{"rms", num(x.rms)}, {"nrmse", num(x.nrmse)}, {"r2", num(x.r2)}};
    };
    out["channels"].push_back({{"trace", r.trace_files[c.trace]},
                               {"channel", FitChannelColumn(c.channel)},
                               {"unit", FitChannelUnit(c.channel)},
                               {"sigma", num(c.sigma)},
                               {"sigma_source", c.sigma_given ? "given" : "estimated"},
                               {"samples", c.samples},
                               {"before", q(c.before)},
                               {"after", q(c.after)}});
  }
  out["quality_gate"] = {{"passed", r.gate_passed},
                         {"failures", r.gate_failures},
                         {"determined", r.determined},
                         {"undetermined", r.undetermined},
                         {"weak_directions", r.weak_directions}};
  out["warnings"] = r.warnings;
  out["vehicle"] = json::object();
  r.vehicle.Visit(
      [&](const char* name, const double& v, const FieldInfo&) { out["vehicle"][name] = v; });
  return out;
}

namespace {

std::string ParameterTable(const FitResult& r, bool markdown) {
  Table text({{"parameter", Align::kLeft, 32, 2},
              {"start", Align::kRight, 12},
              {"estimate", Align::kRight, 12},
              {"std dev", Align::kRight, 12},
              {"change", Align::kRight, 9},
              {"unit", Align::kLeft, 0, 2}});
  Table md({{"parameter"}, {"unit"}, {"start"}, {"estimate"}, {"std dev"}, {"change"}, {"bounds"}});
  for (const FitParameterReport& p : r.parameters) {
    const std::string change =
        p.start != 0 ? Format(100.0 * (p.estimate / p.start - 1.0), 3) + " %" : "n/a";
    const std::string std_dev = std::isfinite(p.std_dev) ? Format(p.std_dev, 3) : "undetermined";
    const std::string at_bound = p.at_bound ? " (at bound)" : "";
    text.Row({p.name, Format(p.start), Format(p.estimate), std_dev, change, p.unit + at_bound});
    md.Row({p.name, p.unit, Format(p.start), Format(p.estimate), std_dev, change,
            "[" + Format(p.lower) + ", " + Format(p.upper) + "]" + at_bound});
  }
  return markdown ? md.Markdown() : text.Text();
}

std::string CorrelationTable(const FitResult& r, bool markdown) {
  if (r.parameters.size() < 2) return "";
  std::ostringstream s;
  if (markdown) {
    s << "| |";
    for (size_t j = 0; j < r.parameters.size(); ++j) s << " " << j + 1 << " |";
    s << "\n|---|";
    for (size_t j = 0; j < r.parameters.size(); ++j) s << "---|";
    s << "\n";
  }
  for (size_t i = 0; i < r.parameters.size(); ++i) {
    s << (markdown ? "| " + std::to_string(i + 1) + " " + r.parameters[i].name + " |"
                   : "  " + std::to_string(i + 1) + " ");
    for (size_t j = 0; j < r.parameters.size(); ++j) {
      const double c = r.correlation.empty() ? kNaN : r.correlation[i][j];
      s << (std::isfinite(c) ? fmt::format(" {:+6.3f}", c) : fmt::format(" {:>6}", "n/a"))
        << (markdown ? " |" : "");
    }
    s << (markdown ? "\n" : "  " + r.parameters[i].name + "\n");
  }
  return s.str();
}

// Per channel: sigma and RMS, NRMSE, R^2 before -> after (or, for a validation, once). The text
// of a fit pairs each figure's two values under one title, "RMS before -> after".
std::string ChannelTable(const FitResult& r, bool markdown) {
  const bool both = r.solved;
  Table md(both ? std::vector<TableColumn>{{"trace"},
                                           {"channel"},
                                           {"sigma"},
                                           {"RMS before"},
                                           {"RMS after"},
                                           {"NRMSE before"},
                                           {"NRMSE after"},
                                           {"R^2 before"},
                                           {"R^2 after"}}
                : std::vector<TableColumn>{
                      {"trace"}, {"channel"}, {"sigma"}, {"RMS"}, {"NRMSE"}, {"R^2"}});
  Table after({{"trace", Align::kLeft, 20, 2},
               {"channel", Align::kLeft, 16},
               {"sigma", Align::kLeft, 12},
               {"RMS", Align::kRight, 9},
               {"NRMSE", Align::kRight, 8},
               {"R^2", Align::kRight, 7}});
  std::string paired =
      both ? fmt::format("  {:<20} {:<16} {:<12} {:<23} {:<21} {}\n", "trace", "channel", "sigma",
                         "RMS before -> after", "NRMSE before -> after", "R^2 before -> after")
           : "";
  for (const FitChannelReport& c : r.channels) {
    const std::string trace = FileStem(r.trace_files[c.trace]);
    const std::string sigma = Format(c.sigma, 3) + (c.sigma_given ? "" : " est");
    const std::string column = FitChannelColumn(c.channel);
    const std::string sigma_unit = sigma + " " + FitChannelUnit(c.channel);
    const std::string rms = Format(c.after.rms, 4), nrmse = Format(c.after.nrmse, 3),
                      r2 = Format(c.after.r2, 4);
    if (both) {
      const std::string rms0 = Format(c.before.rms, 4), nrmse0 = Format(c.before.nrmse, 3),
                        r20 = Format(c.before.r2, 4);
      md.Row({trace, column, sigma_unit, rms0, rms, nrmse0, nrmse, r20, r2});
      paired += fmt::format("  {:<20} {:<16} {:<12} {:>9} -> {:<9} {:>8} -> {:<8} {:>7} -> {}\n",
                            trace, column, sigma, rms0, rms, nrmse0, nrmse, r20, r2);
    } else {
      md.Row({trace, column, sigma_unit, rms, nrmse, r2});
      after.Row({trace, column, sigma, rms, nrmse, r2});
    }
  }
  if (markdown) return md.Markdown();
  return both ? paired : after.Text();
}

}  // namespace

std::string FitSummaryText(const FitResult& r) {
  std::ostringstream s;
  for (size_t t = 0; t < r.trace_files.size(); ++t) {
    s << "trace " << r.trace_files[t] << ": " << r.curves[t].t_s.size() << " rows, "
      << r.trace_modes[t];
    if (r.solved) {
      s << ", " << r.trace_segments[t] << " segment" << (r.trace_segments[t] == 1 ? "" : "s");
    }
    s << "\n";
  }
  if (r.solved) {
    s << "solver: " << r.iterations << " Levenberg-Marquardt iterations, cost "
      << Format(r.initial_cost, 4) << " -> " << Format(r.final_cost, 4) << ", " << r.termination
      << "\n";
    s << "parameters (std dev from ceres::Covariance";
    if (r.covariance_scale != 1.0) s << " x reduced chi-square " << Format(r.covariance_scale, 3);
    s << "):\n" << ParameterTable(r, false);
    if (r.parameters.size() > 1) s << "correlation:\n" << CorrelationTable(r, false);
    if (!r.friction_free) {
      s << "friction_coefficient " << Format(r.friction_coefficient)
        << " (fixed; a trace's mu column takes precedence)\n";
    }
  } else {
    s << "no free parameters: model validation only\n";
  }
  s << (r.solved ? "fit quality (free simulation of each whole trace):\n"
                 : "model vs measurement (free simulation of each whole trace):\n")
    << ChannelTable(r, false) << QualityGateText(r, false);
  return s.str();
}

std::string FitReportMarkdown(const FitResult& r, const std::vector<std::string>& plots) {
  std::ostringstream s;
  s << "# yawlab fit report\n\n";
  s << (r.solved ? "Fitted " + std::to_string(r.parameters.size()) + " parameter(s)"
                 : std::string("Model validation (no free parameters)"))
    << " on " << r.trace_files.size() << " trace(s).\n\n";
  s << "| trace | rows | speed input | segments |\n|---|---|---|---|\n";
  for (size_t t = 0; t < r.trace_files.size(); ++t) {
    s << "| " << r.trace_files[t] << " | " << r.curves[t].t_s.size() << " | " << r.trace_modes[t]
      << " | " << r.trace_segments[t] << " |\n";
  }
  s << "\n";
  if (r.solved) s << QualityGateText(r, true) << "\n";
  if (!r.warnings.empty()) {
    s << "## Warnings\n\n";
    for (const std::string& w : r.warnings) s << "- " << w << "\n";
    s << "\n";
  }
  if (r.solved) {
    s << "## Parameters\n\nSolver: " << r.iterations << " Levenberg-Marquardt iterations, cost "
      << Format(r.initial_cost, 4) << " -> " << Format(r.final_cost, 4) << "; " << r.termination
      << ": " << r.solver_message << ".\n\n";
    s << "Standard deviations from `ceres::Covariance` with the residuals divided by each "
         "channel's noise sigma";
    if (r.covariance_scale != 1.0) {
      s << ", times the reduced chi-square " << Format(r.covariance_scale, 4)
        << " (some sigmas were estimated from the data)";
    }
    s << ".\n\n" << ParameterTable(r, true) << "\n";
    if (r.parameters.size() > 1) s << "Correlation:\n\n" << CorrelationTable(r, true) << "\n";
  }
  s << (r.solved ? "## Fit quality\n\n" : "## Model vs measurement\n\n")
    << "Free simulation of each whole trace from its (fitted) initial state; "
       "NRMSE = RMS / (max - min of the measured channel).\n\n"
    << ChannelTable(r, true) << "\n";
  if (!plots.empty()) {
    s << "## Measured vs fitted\n\n";
    for (const std::string& p : plots) s << "![" << p << "](" << p << ")\n\n";
  }
  return s.str();
}

std::string FitCurvesCsv(const FitCurves& curves) {
  std::string out = "t_s";
  for (int c = 0; c < kNumFitChannels; ++c) {
    if (curves.measured[c].empty()) continue;
    for (const char* prefix : {"measured_", "before_", "fitted_"}) {
      out += std::string(",") + prefix + kChannels[c].column;
    }
  }
  out += "\n";
  for (size_t k = 0; k < curves.t_s.size(); ++k) {
    out += FormatCsvNumber(curves.t_s[k]);
    for (int c = 0; c < kNumFitChannels; ++c) {
      if (curves.measured[c].empty()) continue;
      for (const std::vector<double>* v :
           {&curves.measured[c], &curves.before[c], &curves.after[c]}) {
        out += "," + FormatCsvNumber(k < v->size() ? (*v)[k] : kNaN);
      }
    }
    out += "\n";
  }
  return out;
}

}  // namespace yawlab
