// The cells of the report tables: numbers with a fixed number of decimals, and text made safe for
// a Markdown table.
#pragma once

#include <string>

namespace yawlab {

// `v` with `digits` decimals, "-" when it is not finite: the cell format of every report table.
std::string FixedOrDash(double v, int digits);

// FixedOrDash without the trailing zeros of its decimals, or the point they leave (0.60 -> "0.6",
// 1.00 -> "1"): the friction in file and requirement names.
std::string TrimmedFixed(double v, int digits);

// `text` for a Markdown table cell: every '|' escaped ("|beta|" would split the cell) and line
// breaks turned into spaces.
std::string MarkdownCell(const std::string& text);

}  // namespace yawlab
