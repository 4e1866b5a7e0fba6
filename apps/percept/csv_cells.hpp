// The cells of one CSV line (RFC 4180 quoting) with the 1-based column where each starts, so the
// readers of `percept eval` can report file:line:column.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace percept::cli {

std::vector<std::pair<std::string, int>> csv_cells(const std::string& line);

// `text` as one Markdown table cell: a `|` (in a condition's value) would start another column.
std::string markdown_cell(const std::string& text);

}  // namespace percept::cli
