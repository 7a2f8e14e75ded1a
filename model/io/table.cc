#include "model/io/table.h"

#include <fmt/format.h>

#include <stdexcept>
#include <utility>

namespace yawlab {

Table::Table(std::vector<TableColumn> columns) : columns_(std::move(columns)) {}

Table& Table::Row(std::vector<std::string> cells) {
  if (cells.size() != columns_.size()) {
    throw std::logic_error(
        fmt::format("Table::Row: {} cells for {} columns", cells.size(), columns_.size()));
  }
  rows_.push_back(std::move(cells));
  return *this;
}

std::vector<std::string> Table::Titles() const {
  std::vector<std::string> titles;
  for (const TableColumn& c : columns_) titles.push_back(c.title);
  return titles;
}

std::string Table::TextLine(const std::vector<std::string>& cells) const {
  std::string line;
  for (size_t i = 0; i < columns_.size(); ++i) {
    const TableColumn& c = columns_[i];
    line.append(static_cast<size_t>(c.gap), ' ');
    line += c.align == Align::kLeft ? fmt::format("{:<{}}", cells[i], c.width)
                                    : fmt::format("{:>{}}", cells[i], c.width);
  }
  return line + "\n";
}

std::string Table::Text() const {
  std::string out = TextLine(Titles());
  for (const auto& row : rows_) out += TextLine(row);
  return out;
}

std::string Table::Markdown() const {
  const auto line = [](const std::vector<std::string>& cells) {
    std::string out = "|";
    for (const std::string& cell : cells) out += " " + cell + " |";
    return out + "\n";
  };
  std::string out = line(Titles()) + "|";
  for (const TableColumn& c : columns_) out += c.align == Align::kRight ? "---:|" : "---|";
  out += "\n";
  for (const auto& row : rows_) out += line(row);
  return out;
}

std::string Table::Csv() const {
  const auto line = [](const std::vector<std::string>& cells) {
    std::string out;
    for (size_t i = 0; i < cells.size(); ++i) out += (i > 0 ? "," : "") + cells[i];
    return out + "\n";
  };
  std::string out = line(Titles());
  for (const auto& row : rows_) out += line(row);
  return out;
}

}  // namespace yawlab
