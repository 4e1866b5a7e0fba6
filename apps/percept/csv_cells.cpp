#include "csv_cells.hpp"

namespace percept::cli {

std::vector<std::pair<std::string, int>> csv_cells(const std::string& line) {
  std::vector<std::pair<std::string, int>> out;
  std::string cell;
  int column = 1;
  bool quoted = false;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    const char c = i < line.size() ? line[i] : ',';
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back(cell, column);
      cell.clear();
      column = static_cast<int>(i) + 2;
    } else if (c != '\r') {
      cell += c;
    }
  }
  return out;
}

std::string markdown_cell(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace percept::cli
