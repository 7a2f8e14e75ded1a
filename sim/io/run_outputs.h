// Writers of a run's outputs: the trace CSV (docs/file-formats.md, "trace.csv"), metrics.json and
// the short summary the commands print. Non-finite values (a diagnostic a controller does not have)
// are written as empty CSV cells and JSON nulls, never as "nan".
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "model/io/atomic_file.h"
#include "sim/scenario.h"
#include "sim/simulator.h"

namespace yawlab {

std::string TraceCsv(const SimulationResult& result);

// trace.csv written as a run records it (SimulationOptions::trace_sink), the bytes of TraceCsv:
// each row formatted as it comes and written out every 32 KB, so neither the trace nor its text
// (400 KB for an 8 s run; every fresh page a page fault) is held. The file appears, complete, at
// Commit (atomically, without fsync: model/io/atomic_file.h); without a Commit it never does.
class TraceCsvWriter : public TraceSink {
 public:
  explicit TraceCsvWriter(const std::string& path);
  void Add(const TraceRow& row) override;
  void Commit();

 private:
  static constexpr size_t kChunk = 32 * 1024;
  AtomicFileWriter file_;
  std::string chunk_;       // text not yet written
  std::vector<char> line_;  // one row's cells; empty until the first row
};
nlohmann::json MetricsJson(const SimulationResult& result, const Scenario& scenario);
std::string SummaryText(const SimulationResult& result, const Scenario& scenario);

// Writes DIR/trace.csv and DIR/metrics.json, each atomically (without fsync: they survive a
// crash of the process, not of the OS; model/io/atomic_file.h); creates DIR.
void WriteRunOutputs(const std::string& dir, const SimulationResult& result,
                     const Scenario& scenario);
// ... DIR/metrics.json alone (DIR exists), for a run whose trace went to a TraceCsvWriter.
void WriteMetricsFile(const std::string& dir, const SimulationResult& result,
                      const Scenario& scenario);

}  // namespace yawlab
