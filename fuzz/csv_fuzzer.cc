// Fuzz target for CSV traces and tables (model/io/csv.h): the input is the content of a CSV file,
// read with the time column t_s (as traces and steering tables are) and without one. The reader may
// reject it only with an InputError; a table it accepts must have rows as wide as its header, a
// strictly increasing finite time column, and only finite or empty (NaN) cells. Anything else
// aborts.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_support.h"
#include "model/io/csv.h"
#include "model/io/errors.h"

namespace yawlab {
namespace {

void CheckTable(const CsvTable& table, const std::string& time_column) {
  if (table.columns.empty() || table.rows.empty()) fuzz::Die("a table without columns or rows");
  for (const std::vector<double>& row : table.rows) {
    if (row.size() != table.columns.size()) fuzz::Die("a row narrower or wider than the header");
    for (const double value : row) {
      if (std::isinf(value)) fuzz::Die("an infinite cell");
    }
  }
  for (const std::string& column : table.columns) {
    try {
      table.Column(column);
    } catch (const InputError&) {
      // An empty cell in the column: expected.
    }
  }
  if (!time_column.empty()) {
    const int index = table.ColumnIndex(time_column);
    if (index < 0) fuzz::Die("no time column");
    double previous = -HUGE_VAL;
    for (const std::vector<double>& row : table.rows) {
      const double t = row[static_cast<size_t>(index)];
      if (!std::isfinite(t) || !(t > previous)) fuzz::Die("time is not finite and increasing");
      previous = t;
    }
  }
}

}  // namespace
}  // namespace yawlab

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = yawlab::fuzz::WorkDir() + "/trace.csv";
  yawlab::fuzz::WriteFile(path, data, size);
  for (const char* time_column : {"t_s", ""}) {
    yawlab::fuzz::ExpectOnlyInputErrors(
        path, [&] { yawlab::CheckTable(yawlab::ReadCsv(path, time_column), time_column); });
  }
  return 0;
}
