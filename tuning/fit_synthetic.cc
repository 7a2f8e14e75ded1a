// Synthetic traces made by yawlab itself (data/traces/) and the chirp steering they use.
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

#include "model/io/csv.h"
#include "model/units.h"
#include "sim/simulator.h"
#include "tuning/fit.h"
#include "tuning/fit_internal.h"

namespace yawlab {

using namespace fit_internal;  // NOLINT: the fit's shared helpers

// ---------------------------------------------------------------------------------------------
// Synthetic traces.

SteeringProfile ChirpSteering(double amplitude_deg, double f0_hz, double f1_hz, double start_s,
                              double end_s, double dt_s) {
  SteeringProfile s;
  s.kind = SteeringProfile::Kind::kTable;
  const long n = std::lround(end_s / dt_s);
  const double length_s = end_s - start_s;
  for (long k = 0; k <= n; ++k) {
    const double t = k * dt_s;
    const double tau = t - start_s;
    double v = 0.0;
    if (tau > 0) {
      v = amplitude_deg *
          std::sin(2.0 * kPi * (f0_hz * tau + (f1_hz - f0_hz) * tau * tau / (2.0 * length_s)));
    }
    s.table_time_s.push_back(t);
    s.table_steer_deg.push_back(v);
  }
  return s;
}

CsvTable MakeSyntheticTrace(const SyntheticTraceSpec& spec) {
  SimulationResult run = Simulate(spec.scenario, spec.controller);
  if (run.status != RunStatus::kCompleted) {
    throw std::runtime_error("synthetic trace: the run did not complete: " + run.message);
  }
  CsvTable table;
  table.file = spec.scenario.name;
  table.columns.push_back("t_s");
  for (const std::string& c : spec.columns) table.columns.push_back(c);
  std::mt19937_64 rng(spec.seed);
  const auto uniform = [&]() {  // in (0, 1]
    return 1.0 - static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
  };
  const auto gaussian = [&]() {
    const double u1 = uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  };
  for (const TraceRow& row : run.trace) {
    std::map<std::string, double> values;
    row.VisitColumns([&](const char* name, double v) { values[name] = v; });
    std::vector<double> out = {row.t_s};
    for (const std::string& c : spec.columns) {
      const auto it = values.find(c);
      if (it == values.end()) throw std::runtime_error("synthetic trace: no column '" + c + "'");
      double v = it->second;
      const auto noise = spec.noise.find(c);
      if (noise != spec.noise.end() && noise->second > 0) v += noise->second * gaussian();
      out.push_back(v);
    }
    table.rows.push_back(out);
  }
  return table;
}

std::string CsvTableText(const CsvTable& table) {
  std::string out;
  for (size_t j = 0; j < table.columns.size(); ++j) out += (j ? "," : "") + table.columns[j];
  out += "\n";
  for (const std::vector<double>& row : table.rows) {
    for (size_t j = 0; j < row.size(); ++j) out += (j ? "," : "") + FormatCsvNumber(row[j]);
    out += "\n";
  }
  return out;
}

}  // namespace yawlab
