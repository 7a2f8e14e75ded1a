// montecarlo.json, samples.csv, the worst samples' scenario files and the plots of `yawlab
// montecarlo` (validation/montecarlo.h).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>

#include "model/io/atomic_file.h"
#include "model/io/csv.h"
#include "model/units.h"
#include "sim/io/scenario_io.h"
#include "tuning/parallel_map.h"
#include "validation/montecarlo.h"
#include "validation/montecarlo_stats.h"
#include "validation/plot.h"

namespace yawlab {
namespace {

using Json = nlohmann::ordered_json;

// The shortest "%.Ng" that reads back as `v` (exact); "" when not finite.
std::string ExactNumber(double v) {
  if (!std::isfinite(v)) return "";
  std::string text;
  for (int digits = 15; digits <= 17; ++digits) {
    text = fmt::format("{:.{}g}", v, digits);
    if (std::strtod(text.c_str(), nullptr) == v) break;
  }
  return text;
}

// The failure events, each a function of one scored run's metrics.
struct Failure {
  const char* name;
  const char* criterion;
  bool (*failed)(const Metrics&);
};
const Failure kFailures[] = {
    {"spin", "|beta| exceeded the scenario's spin_beta_deg (15 deg by default) at some time",
     [](const Metrics& m) { return m.spun; }},
    {"beta_bound_violation",
     "|beta| exceeded the sideslip bound at some time (beta_bound_violation_rad_s > 0)",
     [](const Metrics& m) { return m.beta_bound_violation_rad_s > 0.0; }},
    {"wheel_lock", "a wheel was locked (slip <= -0.95) at some time (longest_wheel_lock_s > 0)",
     [](const Metrics& m) { return m.longest_wheel_lock_s > 0.0; }},
};

std::vector<std::string> MetricNames() {
  std::vector<std::string> names;
  Metrics().VisitNumbers([&](const char* name, double) { names.push_back(name); });
  return names;
}

std::vector<double> MetricValues(const Metrics& m) {
  std::vector<double> values;
  m.VisitNumbers([&](const char*, double v) { values.push_back(v); });
  return values;
}

Json DistributionJson(const UncertaintyDistribution& d) {
  Json j;
  j["name"] = d.name;
  j["keys"] = d.keys;
  j["type"] = d.TypeName();
  if (d.kind == UncertaintyDistribution::Kind::kDiscrete) {
    j["values"] = d.values;
    j["probabilities"] = d.probabilities;
  } else {
    if (d.kind == UncertaintyDistribution::Kind::kNormal) {
      j["mean"] = d.mean;
      j["sigma"] = d.sigma;
    }
    j["min"] = d.min;
    j["max"] = d.max;
  }
  return j;
}

std::string WorstFileName(const std::string& label, size_t rank, std::uint64_t index) {
  return "worst/" + label + "_top" + std::to_string(rank + 1) + "_sample" + std::to_string(index);
}

Json ScenarioSummary(const MonteCarloOptions& options, const MonteCarloResult& result, size_t s,
                     const std::string& label) {
  std::map<std::string, size_t> counts;
  for (int k = 0; k <= static_cast<int>(SampleStatus::kError); ++k) {
    counts[SampleStatusName(static_cast<SampleStatus>(k))] = 0;
  }
  const std::vector<std::string> names = MetricNames();
  std::vector<std::vector<double>> values(names.size());
  size_t runs = 0, scored = 0;
  size_t failures[3] = {0, 0, 0};
  for (const MonteCarloSample& sample : result.samples) {
    if (!sample.ran) continue;
    const SampleRun& r = sample.runs[s];
    ++runs;
    ++counts[SampleStatusName(r.status)];
    if (!IsScored(r.status)) continue;
    ++scored;
    for (size_t f = 0; f < 3; ++f) failures[f] += kFailures[f].failed(r.metrics) ? 1 : 0;
    const std::vector<double> v = MetricValues(r.metrics);
    for (size_t k = 0; k < v.size(); ++k) {
      if (std::isfinite(v[k])) values[k].push_back(v[k]);
    }
  }
  Json j;
  j["scenario"] = label;
  j["file"] = options.scenarios[s].source_file;
  j["runs"] = runs;
  Json status = Json::object();
  for (int k = 0; k <= static_cast<int>(SampleStatus::kError); ++k) {
    const char* name = SampleStatusName(static_cast<SampleStatus>(k));
    status[name] = counts[name];
  }
  j["status_counts"] = status;
  j["scored_runs"] = scored;
  j["faults"] = runs - scored;
  Json fail = Json::object();
  for (size_t f = 0; f < 3; ++f) {
    const auto [lo, hi] = ClopperPearson(failures[f], scored);
    Json e;
    e["count"] = failures[f];
    e["probability"] = scored > 0 ? Json(static_cast<double>(failures[f]) / scored) : Json(nullptr);
    e["ci95_low"] = lo;
    e["ci95_high"] = hi;
    fail[kFailures[f].name] = e;
  }
  j["failures"] = fail;
  Json metrics = Json::object();
  for (size_t k = 0; k < names.size(); ++k) {
    std::vector<double>& v = values[k];
    std::sort(v.begin(), v.end());
    Json m;
    m["finite"] = v.size();
    for (const auto& [key, p] :
         {std::pair<const char*, double>{"p5", 0.05}, {"p50", 0.5}, {"p95", 0.95}}) {
      m[key] = v.empty() ? Json(nullptr) : Json(Percentile(v, p));
    }
    m["max"] = v.empty() ? Json(nullptr) : Json(v.back());
    metrics[names[k]] = m;
  }
  j["metrics"] = metrics;
  Json worst = Json::array();
  const std::vector<std::uint64_t> top = WorstSamples(result, s, options.worst_per_scenario);
  for (size_t r = 0; r < top.size(); ++r) {
    Json w;
    w["rank"] = r + 1;
    w["sample"] = top[r];
    w["peak_abs_beta_rad"] = result.samples[top[r]].runs[s].metrics.peak_abs_beta_rad;
    w["file"] = WorstFileName(label, r, top[r]) + ".json";
    worst.push_back(w);
  }
  j["worst"] = worst;
  return j;
}

// The per-scenario CSV the scatter plots read, and the histogram CSV of one metric.
std::string ScatterCsv(const MonteCarloOptions& options, const MonteCarloResult& result, size_t s) {
  std::string csv = "sample";
  for (const UncertaintyDistribution& d : options.uncertainty.distributions) csv += "," + d.name;
  csv += ",peak_abs_beta_rad\n";
  for (size_t i = 0; i < result.samples.size(); ++i) {
    const MonteCarloSample& sample = result.samples[i];
    if (!sample.ran || !IsScored(sample.runs[s].status)) continue;
    csv += std::to_string(i);
    for (double v : sample.drawn.values) csv += "," + ExactNumber(v);
    csv += "," + ExactNumber(sample.runs[s].metrics.peak_abs_beta_rad) + "\n";
  }
  return csv;
}

std::string HistogramCsv(const std::vector<double>& v, int bins, double* width) {
  std::string csv = "bin_low,bin_centre,count\n";
  if (v.empty()) return csv;
  const double lo = *std::min_element(v.begin(), v.end());
  const double hi = *std::max_element(v.begin(), v.end());
  *width = hi > lo ? (hi - lo) / bins : std::max(1e-9, std::abs(lo) * 1e-3);
  std::vector<size_t> count(static_cast<size_t>(bins), 0);
  for (double x : v) {
    const int b = std::min(bins - 1, static_cast<int>((x - lo) / *width));
    ++count[static_cast<size_t>(std::max(0, b))];
  }
  for (int b = 0; b < bins; ++b) {
    const double low = lo + b * *width;
    csv += ExactNumber(low) + "," + ExactNumber(low + 0.5 * *width) + "," +
           std::to_string(count[static_cast<size_t>(b)]) + "\n";
  }
  return csv;
}

struct PlotToDraw {
  PlotSpec spec;
  std::string png;
};

// Writes the plot data of scenario `s` and appends its plots.
void ScenarioPlots(const MonteCarloOptions& options, const MonteCarloResult& result, size_t s,
                   const std::string& label, const std::string& dir, std::vector<PlotToDraw>* plots,
                   std::vector<std::string>* files) {
  const auto write = [&](const std::string& path, const std::string& content) {
    WriteFileAtomic(path, content);
    files->push_back(path);
  };
  const std::string scatter = dir + "/" + label + "_samples.csv";
  write(scatter, ScatterCsv(options, result, s));
  struct Hist {
    const char* metric;
    const char* axis;
    double scale;
  };
  const Hist hists[] = {{"peak_abs_beta_rad", "peak |beta| (deg)", kRadToDeg},
                        {"yaw_rate_rms_error_radps", "yaw-rate RMS error (rad/s)", 1.0},
                        {"beta_bound_violation_rad_s", "sideslip-bound violation (rad*s)", 1.0}};
  for (const Hist& h : hists) {
    std::vector<double> v;
    for (const MonteCarloSample& sample : result.samples) {
      if (!sample.ran || !IsScored(sample.runs[s].status)) continue;
      sample.runs[s].metrics.VisitNumbers([&](const char* name, double x) {
        if (h.metric == std::string(name) && std::isfinite(x)) v.push_back(x * h.scale);
      });
    }
    double width = 1.0;
    const std::string csv = dir + "/" + label + "_hist_" + h.metric + ".csv";
    write(csv, HistogramCsv(v, 30, &width));
    PlotToDraw p;
    p.png = dir + "/" + label + "_hist_" + h.metric + ".png";
    p.spec.title = label + ": " + h.axis + " over " + std::to_string(v.size()) + " scored runs";
    p.spec.x_label = h.axis;
    p.spec.y_label = "runs";
    p.spec.series.push_back({csv, "bin_centre", "count", "runs per bin", 1.0, "boxes"});
    p.spec.extra_commands = {fmt::format("set boxwidth {:.12g} absolute", width),
                             "set style fill solid 0.6 border -1", "set yrange [0:*]"};
    plots->push_back(p);
  }
  const std::string spin = fmt::format(
      "set arrow from graph 0, first {0:.12g} to graph 1, first {0:.12g} nohead dt 2 lc rgb "
      "'black'",
      options.scenarios[s].spin_beta_deg);
  // The y range reaches the spin threshold, so that its line is always in view.
  double top_deg = options.scenarios[s].spin_beta_deg;
  for (const MonteCarloSample& sample : result.samples) {
    if (sample.ran && IsScored(sample.runs[s].status)) {
      top_deg = std::max(top_deg, sample.runs[s].metrics.peak_abs_beta_rad * kRadToDeg);
    }
  }
  const std::string range = fmt::format("set yrange [0:{:.12g}]", 1.05 * top_deg);
  for (const UncertaintyDistribution& d : options.uncertainty.distributions) {
    PlotToDraw p;
    p.png = dir + "/" + label + "_peak_beta_vs_" + d.name + ".png";
    p.spec.title = label + ": peak |beta| against " + d.name + " (dashed: the spin threshold)";
    p.spec.x_label = d.name + " (" + d.keys.front() + (d.keys.size() > 1 ? ", ..." : "") + ")";
    p.spec.y_label = "peak |beta| (deg)";
    p.spec.series.push_back(
        {scatter, d.name, "peak_abs_beta_rad", "samples", kRadToDeg, "points pt 7 ps 0.4"});
    p.spec.extra_commands = {spin, range};
    plots->push_back(p);
  }
}

}  // namespace

std::vector<std::string> ScenarioLabels(const MonteCarloOptions& options) {
  std::vector<std::string> labels;
  std::set<std::string> used;
  for (const Scenario& s : options.scenarios) {
    std::string label = s.name;
    for (int k = 2; used.count(label); ++k) label = s.name + "_" + std::to_string(k);
    used.insert(label);
    labels.push_back(label);
  }
  return labels;
}

std::vector<std::uint64_t> WorstSamples(const MonteCarloResult& result, size_t s, size_t count) {
  std::vector<std::uint64_t> indices;
  for (std::uint64_t i = 0; i < result.samples.size(); ++i) {
    const MonteCarloSample& sample = result.samples[i];
    if (sample.ran && IsScored(sample.runs[s].status)) indices.push_back(i);
  }
  const auto beta = [&](std::uint64_t i) {
    return result.samples[i].runs[s].metrics.peak_abs_beta_rad;
  };
  const size_t n = std::min(count, indices.size());
  std::partial_sort(indices.begin(), indices.begin() + static_cast<std::ptrdiff_t>(n),
                    indices.end(), [&](std::uint64_t a, std::uint64_t b) {
                      return beta(a) > beta(b) || (beta(a) == beta(b) && a < b);
                    });
  indices.resize(n);
  return indices;
}

Scenario SampleScenario(const MonteCarloOptions& options, size_t s, const MonteCarloSample& sample,
                        std::uint64_t index) {
  Scenario scenario =
      ApplySample(options.scenarios[s], options.uncertainty.distributions, sample.drawn);
  scenario.name = ScenarioLabels(options)[s] + "_sample" + std::to_string(index);
  std::string values;
  for (size_t k = 0; k < sample.drawn.values.size(); ++k) {
    values += (k > 0 ? ", " : "") + options.uncertainty.distributions[k].name + " = " +
              ExactNumber(sample.drawn.values[k]);
  }
  scenario.description = "yawlab montecarlo sample " + std::to_string(index) + " of seed " +
                         std::to_string(options.seed) + " (uncertainty " +
                         options.uncertainty.name + ") on " + options.scenarios[s].name + " (" +
                         options.scenarios[s].source_file + "): " + values + "; sensor seed " +
                         std::to_string(sample.drawn.sensor_seed);
  return scenario;
}

nlohmann::ordered_json MonteCarloJson(const MonteCarloOptions& options,
                                      const MonteCarloResult& result) {
  Json j;
  j["format"] = "yawlab montecarlo 1";
  j["controller"] = options.controller.name;
  j["controller_file"] = options.controller_file;
  j["uncertainty"] = options.uncertainty.name;
  j["uncertainty_file"] = options.uncertainty.file;
  j["seed"] = options.seed;
  j["samples_requested"] = options.samples;
  j["samples_finished"] = result.finished;
  j["interrupted"] = result.interrupted;
  Json criteria = Json::object();
  for (const Failure& f : kFailures) criteria[f.name] = f.criterion;
  criteria["scored_runs"] =
      "runs that completed, stopped or spun; diverged (a numerical fault), invalid (an "
      "impossible sampled scenario) and error runs are faults, counted but not scored";
  criteria["interval"] = "95 % Clopper-Pearson (exact) interval of each failure probability";
  j["criteria"] = criteria;
  j["percentile_definition"] =
      "linear interpolation between order statistics (Hyndman-Fan type 7): for m finite values "
      "sorted ascending, h = (m - 1) p, x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h])";
  Json dists = Json::array();
  for (const UncertaintyDistribution& d : options.uncertainty.distributions) {
    dists.push_back(DistributionJson(d));
  }
  j["distributions"] = dists;
  Json scenarios = Json::array();
  const std::vector<std::string> labels = ScenarioLabels(options);
  for (size_t s = 0; s < options.scenarios.size(); ++s) {
    scenarios.push_back(ScenarioSummary(options, result, s, labels[s]));
  }
  j["scenarios"] = scenarios;
  return j;
}

std::string SamplesCsv(const MonteCarloOptions& options, const MonteCarloResult& result) {
  std::string csv = "sample";
  for (const UncertaintyDistribution& d : options.uncertainty.distributions) csv += "," + d.name;
  csv += ",sensor_seed,scenario,status";
  for (const std::string& name : MetricNames()) csv += "," + name;
  csv += ",spun,message\n";
  const std::vector<std::string> labels = ScenarioLabels(options);
  for (size_t i = 0; i < result.samples.size(); ++i) {
    const MonteCarloSample& sample = result.samples[i];
    if (!sample.ran) continue;
    std::string head = std::to_string(i);
    for (double v : sample.drawn.values) head += "," + ExactNumber(v);
    head += "," + std::to_string(sample.drawn.sensor_seed);
    for (size_t s = 0; s < sample.runs.size(); ++s) {
      const SampleRun& r = sample.runs[s];
      csv += head + "," + labels[s] + "," + SampleStatusName(r.status);
      for (double v : MetricValues(r.metrics))
        csv += "," + (IsScored(r.status) ? ExactNumber(v) : "");
      csv += std::string(",") + (r.metrics.spun ? "1" : "0") + "," + CsvText(r.message) + "\n";
    }
  }
  return csv;
}

void WriteMonteCarloOutputs(const MonteCarloOptions& options, MonteCarloResult* result) {
  const std::string& out = options.out_dir;
  EnsureDirectory(out + "/worst");
  const auto write = [&](const std::string& path, const std::string& content) {
    WriteFileAtomic(path, content);
    result->files.push_back(path);
  };
  const std::vector<std::string> labels = ScenarioLabels(options);
  for (size_t s = 0; s < options.scenarios.size(); ++s) {
    const std::vector<std::uint64_t> top = WorstSamples(*result, s, options.worst_per_scenario);
    for (size_t r = 0; r < top.size(); ++r) {
      const std::string base = WorstFileName(labels[s], r, top[r]);
      const Scenario scenario = SampleScenario(options, s, result->samples[top[r]], top[r]);
      std::string table;
      if (scenario.steering.kind == SteeringProfile::Kind::kTable) {
        table = base.substr(base.find('/') + 1) + "_steering.csv";
        write(out + "/worst/" + table, SteeringTableCsv(scenario.steering));
      }
      write(out + "/" + base + ".json", ScenarioToJson(scenario, table).dump(2) + "\n");
    }
  }
  write(out + "/samples.csv", SamplesCsv(options, *result));
  if (options.plots) {
    const std::string dir = out + "/plots";
    EnsureDirectory(dir);
    std::vector<PlotToDraw> plots;
    for (size_t s = 0; s < options.scenarios.size(); ++s) {
      ScenarioPlots(options, *result, s, labels[s], dir, &plots, &result->files);
    }
    std::vector<std::string> errors(plots.size());
    ParallelFor(options.jobs, plots.size(),
                [&](size_t i) { RenderPlot(plots[i].spec, plots[i].png, &errors[i]); });
    for (size_t i = 0; i < plots.size(); ++i) {
      if (errors[i].empty()) {
        result->files.push_back(plots[i].png);
      } else {
        result->warnings.push_back(errors[i]);
      }
    }
  }
  result->summary = MonteCarloJson(options, *result);
  write(out + "/montecarlo.json", result->summary.dump(2) + "\n");
}

}  // namespace yawlab
