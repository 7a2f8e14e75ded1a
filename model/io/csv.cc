#include "model/io/csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "model/io/read_file.h"

namespace yawlab {
namespace {

std::string Trim(const std::string& s) {
  const size_t begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const size_t end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    fields.push_back(Trim(line.substr(start, comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::string ColumnList(const std::vector<std::string>& columns) {
  std::string out;
  for (const std::string& c : columns) out += (out.empty() ? "" : ", ") + c;
  return out;
}

std::string Where(const std::string& file, int line) { return file + ":" + std::to_string(line); }

// The value of one non-empty cell, or an InputError naming line and column.
double ParseCell(const std::string& text, const std::string& file, int line,
                 const std::string& column) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  // strtod also reads hexadecimal ("0x1p3"); a trace cell is decimal, so that is a typo.
  if (end == begin || *end != '\0' || text.find_first_of("xX") != std::string::npos) {
    throw InputError(Where(file, line) + ": column '" + column + "': expected a number, got '" +
                     text + "'");
  }
  if (!std::isfinite(value)) {
    throw InputError(Where(file, line) + ": column '" + column + "': '" + text +
                     "' is not a finite number (leave the cell empty for \"no value\")");
  }
  return value;
}

}  // namespace

int CsvTable::ColumnIndex(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<double> CsvTable::Column(const std::string& name) const {
  const int index = ColumnIndex(name);
  if (index < 0) {
    throw InputError(file + ": no column '" + name + "' (the columns are: " + ColumnList(columns) +
                     ")");
  }
  std::vector<double> values;
  values.reserve(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    const double value = rows[i][static_cast<size_t>(index)];
    if (std::isnan(value)) {
      throw InputError(Where(file, LineOfRow(i)) + ": column '" + name +
                       "': empty cell, but a value is needed here");
    }
    values.push_back(value);
  }
  return values;
}

CsvTable ParseCsvText(const std::string& text, const std::string& file,
                      const std::string& time_column) {
  std::vector<std::string> lines;
  {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines.push_back(line);
    }
  }
  while (!lines.empty() && Trim(lines.back()).empty()) lines.pop_back();
  if (lines.empty())
    throw InputError(file + ": empty file (expected a header row of column names)");
  // A UTF-8 byte-order mark, as spreadsheet programs write, is not part of the first name.
  if (lines.front().rfind("\xEF\xBB\xBF", 0) == 0) lines.front().erase(0, 3);

  CsvTable table;
  table.file = file;
  table.columns = SplitFields(lines.front());
  std::set<std::string> seen;
  for (size_t j = 0; j < table.columns.size(); ++j) {
    std::string& name = table.columns[j];
    if (name.size() >= 2 && name.front() == '"' && name.back() == '"') {
      name = name.substr(1, name.size() - 2);
    }
    if (name.empty()) {
      throw InputError(Where(file, 1) + ": header: column " + std::to_string(j + 1) +
                       " has no name (expected a header row of column names)");
    }
    if (!seen.insert(name).second) {
      throw InputError(Where(file, 1) + ": header: column '" + name + "' appears twice");
    }
    // A number as a column name means the header row is missing.
    char* end = nullptr;
    std::strtod(name.c_str(), &end);
    if (end != name.c_str() && *end == '\0') {
      throw InputError(Where(file, 1) + ": header: expected column names, got the number '" + name +
                       "' (is the header row missing?)");
    }
  }
  if (lines.size() < 2) {
    throw InputError(
        file + ": no data rows after the header (columns: " + ColumnList(table.columns) + ")");
  }

  const int time_index = time_column.empty() ? -1 : table.ColumnIndex(time_column);
  if (!time_column.empty() && time_index < 0) {
    const bool other_separator =
        table.columns.size() == 1 && table.columns[0].find_first_of(";\t") != std::string::npos;
    throw InputError(Where(file, 1) + ": no time column '" + time_column +
                     "' in the header (the columns are: " + ColumnList(table.columns) + ")" +
                     (other_separator ? "; the fields must be separated by commas" : ""));
  }

  const size_t width = table.columns.size();
  table.rows.reserve(lines.size() - 1);
  for (size_t i = 1; i < lines.size(); ++i) {
    const int line = static_cast<int>(i) + 1;
    if (Trim(lines[i]).empty()) {
      throw InputError(Where(file, line) + ": blank line (expected " + std::to_string(width) +
                       " fields, as in the header)");
    }
    const std::vector<std::string> fields = SplitFields(lines[i]);
    if (fields.size() != width) {
      throw InputError(Where(file, line) + ": " + std::to_string(fields.size()) + " field" +
                       (fields.size() == 1 ? "" : "s") + ", but the header has " +
                       std::to_string(width) + " columns (" + ColumnList(table.columns) + ")");
    }
    std::vector<double> row(width);
    for (size_t j = 0; j < width; ++j) {
      row[j] = fields[j].empty() ? std::numeric_limits<double>::quiet_NaN()
                                 : ParseCell(fields[j], file, line, table.columns[j]);
    }
    if (time_index >= 0) {
      const double t = row[static_cast<size_t>(time_index)];
      if (std::isnan(t)) {
        throw InputError(Where(file, line) + ": column '" + time_column +
                         "': empty time cell (every row needs a time)");
      }
      if (!table.rows.empty()) {
        const double previous = table.rows.back()[static_cast<size_t>(time_index)];
        if (!(t > previous)) {
          throw InputError(Where(file, line) + ": column '" + time_column + "': time " +
                           fields[static_cast<size_t>(time_index)] +
                           " does not increase (the line before has " + FormatCsvNumber(previous) +
                           "; time must be strictly increasing)");
        }
      }
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

CsvTable ReadCsv(const std::string& path, const std::string& time_column) {
  return ParseCsvText(ReadInputFile(path), path, time_column);
}

}  // namespace yawlab
