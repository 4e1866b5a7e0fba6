#include "percept/runtime/diagnostics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

namespace percept {

void Diagnostics::error(SourceLocation where, std::string message, std::string fix) {
  items_.push_back(Diagnostic{std::move(where), std::move(message), std::move(fix)});
}

std::string Diagnostics::format() const {
  return format_problems() + fmt::format("{} error{}; nothing was run.\n", items_.size(), items_.size() == 1 ? "" : "s");
}

std::string Diagnostics::format_problems() const {
  std::vector<Diagnostic> sorted = items_;
  std::stable_sort(sorted.begin(), sorted.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return std::tie(a.where.file, a.where.line, a.where.column) < std::tie(b.where.file, b.where.line, b.where.column);
  });
  std::string out;
  for (const auto& d : sorted) {
    if (!d.where.file.empty()) {
      out += d.where.file;
      if (d.where.line > 0) out += fmt::format(":{}:{}", d.where.line, d.where.column);
      out += ": ";
    }
    out += "error: " + d.message;
    if (!d.where.yaml_path.empty()) out += " [at " + d.where.yaml_path + "]";
    out += "\n";
    if (!d.fix.empty()) out += "  fix: " + d.fix + "\n";
  }
  return out;
}

namespace {
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), 0);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}
}  // namespace

std::vector<std::string> nearest_names(const std::string& word, const std::vector<std::string>& candidates, std::size_t max_results) {
  std::vector<std::pair<std::size_t, std::string>> scored;
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 2);
  for (const auto& c : candidates) {
    std::size_t d = edit_distance(word, c);
    bool contains = c.find(word) != std::string::npos || word.find(c) != std::string::npos;
    if (d <= limit || contains) scored.emplace_back(d, c);
  }
  std::sort(scored.begin(), scored.end());
  std::vector<std::string> out;
  for (std::size_t i = 0; i < scored.size() && i < max_results; ++i) out.push_back(scored[i].second);
  return out;
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  auto near = nearest_names(word, candidates);
  if (near.empty()) return {};
  std::string out = "did you mean ";
  for (std::size_t i = 0; i < near.size(); ++i) out += (i ? (i + 1 == near.size() ? " or " : ", ") : "") + ("'" + near[i] + "'");
  return out + "?";
}

}  // namespace percept
