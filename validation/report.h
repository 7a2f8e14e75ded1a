// Writers of a run's outputs: the trace CSV (docs/file-formats.md, "trace.csv"), metrics.json and
// the short summary the commands print. Non-finite values (a diagnostic a controller does not have)
// are written as empty CSV cells and JSON nulls, never as "nan".
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "control/simulator.h"
#include "model/scenario.h"

namespace yawlab {

std::string TraceCsv(const SimulationResult& result);
nlohmann::json MetricsJson(const SimulationResult& result, const Scenario& scenario);
std::string SummaryText(const SimulationResult& result, const Scenario& scenario);

// `v` with `digits` decimals, "-" when it is not finite: the cell format of every report table.
std::string FixedOrDash(double v, int digits);

// `text` for a Markdown table cell: every '|' escaped ("|beta|" would split the cell) and line
// breaks turned into spaces.
std::string MarkdownCell(const std::string& text);

// Writes DIR/trace.csv and DIR/metrics.json, each atomically (without fsync: they survive a
// crash of the process, not of the OS; model/io/atomic_file.h); creates DIR.
void WriteRunOutputs(const std::string& dir, const SimulationResult& result,
                     const Scenario& scenario);

}  // namespace yawlab
