#include "sim/io/run_outputs.h"

#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "model/io/atomic_file.h"
#include "model/io/csv.h"
#include "model/units.h"

namespace yawlab {
namespace {

nlohmann::json NumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// The trace's header line, and the number of its columns.
std::string TraceCsvHeader(size_t* columns) {
  std::string header;
  *columns = 0;
  TraceRow().VisitColumns([&](const char* name, double) {
    if ((*columns)++ > 0) header += ',';
    header += name;
  });
  return header + '\n';
}

// Appends the CSV line of `row` to *out, formatted in *line (room for every column's cell).
void AppendTraceCsvLine(const TraceRow& row, std::vector<char>* line, std::string* out) {
  char* end = line->data();
  row.VisitColumns([&](const char*, double value) {
    end = WriteCsvNumber(value, end);
    *end++ = ',';
  });
  end[-1] = '\n';  // the last comma
  out->append(line->data(), static_cast<size_t>(end - line->data()));
}

std::vector<char> TraceCsvLineBuffer(size_t columns) {
  return std::vector<char>(columns * (kMaxCsvNumberChars + 1));
}

}  // namespace

std::string TraceCsv(const SimulationResult& result) {
  std::string out;
  if (result.trace.empty()) return out;
  size_t columns = 0;
  out = TraceCsvHeader(&columns);
  out.reserve(out.size() + result.trace.size() * columns * 12);  // about a cell's size
  std::vector<char> line = TraceCsvLineBuffer(columns);
  for (const TraceRow& row : result.trace) AppendTraceCsvLine(row, &line, &out);
  return out;
}

TraceCsvWriter::TraceCsvWriter(const std::string& path)
    : file_(path, Durability::kSurvivesProcessCrash) {
  chunk_.reserve(kChunk + 4096);
}

void TraceCsvWriter::Add(const TraceRow& row) {
  if (line_.empty()) {  // the first row: the header first (none for an empty trace)
    size_t columns = 0;
    chunk_ += TraceCsvHeader(&columns);  // into the reserved buffer: = would replace it
    line_ = TraceCsvLineBuffer(columns);
  }
  AppendTraceCsvLine(row, &line_, &chunk_);
  if (chunk_.size() < kChunk) return;
  file_.Write(chunk_.data(), chunk_.size());
  chunk_.clear();
}

void TraceCsvWriter::Commit() {
  file_.Write(chunk_.data(), chunk_.size());
  file_.Commit();
}

nlohmann::json MetricsJson(const SimulationResult& result, const Scenario& scenario) {
  nlohmann::json j;
  j["scenario"] = scenario.name;
  j["controller"] = result.controller_name;
  j["status"] = RunStatusName(result.status);
  j["message"] = result.message;
  j["end_time_s"] = result.end_time_s;
  j["verdict"] = result.metrics.spun ? "spun" : "stable";
  nlohmann::json m = nlohmann::json::object();
  result.metrics.VisitNumbers([&](const char* name, double v) { m[name] = NumberOrNull(v); });
  m["spun"] = result.metrics.spun;
  j["metrics"] = m;
  return j;
}

std::string SummaryText(const SimulationResult& result, const Scenario& scenario) {
  const Metrics& m = result.metrics;
  return fmt::format(
      "scenario   {} ({})\n"
      "controller {}\n"
      "status     {}{}{}\n"
      "verdict    {}{}\n"
      "peak |beta|            {:.4f} rad ({:.2f} deg)\n"
      "yaw-rate RMS error     {:.4f} rad/s (t >= {:.2f} s, vs the saturated reference)\n"
      "peak |ay|              {:.3f} m/s^2\n"
      "peak |yaw rate|        {:.4f} rad/s\n"
      "peak |roll|            {:.4f} rad\n"
      "sideslip violation     {:.4f} rad*s\n"
      "brake effort           {:.1f} N*m*s\n"
      "AFS effort             {:.4f} rad*s\n"
      "speed loss             {:.3f} m/s\n",
      scenario.name, scenario.source_file, result.controller_name, RunStatusName(result.status),
      result.message.empty() ? "" : ": ", result.message, m.spun ? "spun" : "stable",
      m.spun ? " (|beta| > " + std::to_string(scenario.spin_beta_deg).substr(0, 4) +
                   " deg at t = " + std::to_string(m.spin_time_s).substr(0, 5) + " s)"
             : std::string(),
      m.peak_abs_beta_rad, m.peak_abs_beta_rad * kRadToDeg, m.yaw_rate_rms_error_radps,
      scenario.score_from_s, m.peak_abs_ay_mps2, m.peak_abs_yaw_rate_radps, m.peak_abs_roll_rad,
      m.beta_bound_violation_rad_s, m.brake_effort_Nms, m.afs_effort_rad_s, m.speed_loss_mps);
}

void WriteMetricsFile(const std::string& dir, const SimulationResult& result,
                      const Scenario& scenario) {
  WriteFileAtomic(dir + "/metrics.json", MetricsJson(result, scenario).dump(2) + "\n",
                  Durability::kSurvivesProcessCrash);
}

void WriteRunOutputs(const std::string& dir, const SimulationResult& result,
                     const Scenario& scenario) {
  EnsureDirectory(dir);
  TraceCsvWriter trace(dir + "/trace.csv");
  for (const TraceRow& row : result.trace) trace.Add(row);
  trace.Commit();
  WriteMetricsFile(dir, result, scenario);
}

}  // namespace yawlab
