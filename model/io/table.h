// A table of text cells, printed as aligned text, as a Markdown table or as CSV from one
// description of its columns.
//
// Text: each row is the cells in order, each padded to its column's width (a longer cell
// overflows, as printf's widths do) and preceded by its column's gap of spaces (the first
// column's gap is the table's indent); the titles make the first row. Markdown: "| a | b |", the
// rule "|---|---:|" (right-aligned columns get ":"), then the rows; cells are written as given
// (MarkdownCell escapes a '|'). CSV: the titles, then the rows, joined by commas; cells are
// written as given (CsvText, FormatCsvNumber make them safe).
#pragma once

#include <string>
#include <vector>

namespace yawlab {

enum class Align { kLeft, kRight };

struct TableColumn {
  std::string title;
  Align align = Align::kLeft;
  int width = 0;  // text: minimum width of the cells
  int gap = 1;    // text: spaces before the column
};

class Table {
 public:
  explicit Table(std::vector<TableColumn> columns);
  // Appends a row; a row with another number of cells than the columns is a programming error
  // (std::logic_error).
  Table& Row(std::vector<std::string> cells);
  bool empty() const { return rows_.empty(); }

  std::string Text() const;
  std::string Markdown() const;
  std::string Csv() const;

 private:
  std::string TextLine(const std::vector<std::string>& cells) const;
  std::vector<std::string> Titles() const;

  std::vector<TableColumn> columns_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace yawlab
