// Fuzz target for CSV traces and tables (model/io/csv.h): the input is the content of a CSV file,
// read with the time column t_s (as traces and steering tables are) and without one. The reader may
// reject it only with an InputError; a table it accepts must have rows as wide as its header, a
// strictly increasing finite time column, and only finite or empty (NaN) cells. Anything else
// aborts.
#include <stdlib.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "model/io/csv.h"
#include "model/io/errors.h"

namespace yawlab {
namespace {

[[noreturn]] void Die(const std::string& message) {
  std::fprintf(stderr, "csv_fuzzer: %s\n", message.c_str());
  std::abort();
}

// This process' work folder (WorkDir), never freed: the exit handler still needs it.
const std::string* work_dir = nullptr;

void RemoveWorkDir() {
  std::error_code ignored;
  std::filesystem::remove_all(*work_dir, ignored);
}

// A fresh folder for this process, removed at exit, where the input is written.
const std::string& WorkDir() {
  if (work_dir == nullptr) {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "yawlab-fuzz-csv-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) Die("cannot create a temporary folder");
    work_dir = new std::string(pattern);
    std::atexit(RemoveWorkDir);
  }
  return *work_dir;
}

void WriteFile(const std::string& path, const char* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
  out.close();
  if (!out) Die("cannot write " + path);
}

void CheckTable(const CsvTable& table, const std::string& time_column) {
  if (table.columns.empty() || table.rows.empty()) Die("a table without columns or rows");
  for (const std::vector<double>& row : table.rows) {
    if (row.size() != table.columns.size()) Die("a row narrower or wider than the header");
    for (const double value : row) {
      if (std::isinf(value)) Die("an infinite cell");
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
    if (index < 0) Die("no time column");
    double previous = -HUGE_VAL;
    for (const std::vector<double>& row : table.rows) {
      const double t = row[static_cast<size_t>(index)];
      if (!std::isfinite(t) || !(t > previous)) Die("time is not finite and increasing");
      previous = t;
    }
  }
}

}  // namespace
}  // namespace yawlab

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = yawlab::WorkDir() + "/trace.csv";
  yawlab::WriteFile(path, reinterpret_cast<const char*>(data), size);
  for (const char* time_column : {"t_s", ""}) {
    try {
      yawlab::CheckTable(yawlab::ReadCsv(path, time_column), time_column);
    } catch (const yawlab::InputError& e) {
      // Expected: bad input, reported to the user with the file named.
      if (std::string(e.what()).find(path) == std::string::npos) {
        yawlab::Die(std::string("an InputError that does not name the file: ") + e.what());
      }
    } catch (const std::exception& e) {
      yawlab::Die(std::string("not an InputError: ") + e.what());
    }
  }
  return 0;
}
