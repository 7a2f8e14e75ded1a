// Strict reading of numeric CSV tables (traces, steering tables, measured logs), and the cells the
// writers write (model/io/csv_cells.cc).
//
// A table is a header row of column names (units in the names, `t_s`, `steer_sw_deg`) followed by
// rows of numbers, every row with exactly as many fields as the header. An empty cell means "no
// value" (a trace leaves `rho` empty for an uncontrolled run) and is stored as a quiet NaN; any
// other cell must be a finite number written in full (`nan`, `inf`, `1e999`, `12abc` are errors).
// Every error is an InputError naming FILE:LINE and, for a cell, the column.
#pragma once

#include <string>
#include <vector>

#include "model/io/errors.h"

namespace yawlab {

struct CsvTable {
  std::string file;                       // where it was read from (for messages)
  std::vector<std::string> columns;       // header names, whitespace trimmed
  std::vector<std::vector<double>> rows;  // rows[i][j]: row i (file line i + 2), column j

  // The index of column `name`, -1 if there is none.
  int ColumnIndex(const std::string& name) const;
  // Every value of column `name`. Throws InputError if the column is absent (listing those there
  // are) or if any of its cells is empty (naming the line).
  std::vector<double> Column(const std::string& name) const;
  // The file line of row `row` (the header is line 1).
  static int LineOfRow(size_t row) { return static_cast<int>(row) + 2; }
};

// Reads the CSV file at `path`. Requires a header row and at least one data row. If `time_column`
// is not empty, the table must have that column, with a value in every row, strictly increasing.
// Blank lines at the end of the file are ignored; anywhere else they are errors.
CsvTable ReadCsv(const std::string& path, const std::string& time_column = "t_s");

// Parses CSV text as if it were the content of `file` (same rules as ReadCsv).
CsvTable ParseCsvText(const std::string& text, const std::string& file,
                      const std::string& time_column = "t_s");

// A number for a CSV cell: 9 significant digits, the bytes of printf "%.9g" (std::to_chars);
// NaN (no value) becomes the empty cell.
std::string FormatCsvNumber(double value);
// Appends FormatCsvNumber(value) to *out.
void AppendCsvNumber(double value, std::string* out);
// Writes FormatCsvNumber(value) at `out`, which has room for kMaxCsvNumberChars; returns its end.
inline constexpr int kMaxCsvNumberChars = 24;
char* WriteCsvNumber(double value, char* out);

// Free text for a CSV cell: commas and line breaks become ';' (the readers split on every comma).
std::string CsvText(std::string s);

}  // namespace yawlab
