#include "scene/truth_csv.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <stdexcept>

namespace percept::scene {

namespace {

std::string angle(const std::optional<double>& v) {
  if (!v) return "";
  const double x = std::fabs(*v) < 5e-5 ? 0.0 : *v;  // never "-0.0000"
  return fmt::format("{:.4f}", x);
}
std::string flag(const std::optional<bool>& v) { return v ? (*v ? "1" : "0") : ""; }

// Cells of one CSV line (no quoting: truth files hold numbers only) with their 1-based columns.
std::vector<std::pair<std::string, int>> cells(const std::string& line) {
  std::vector<std::pair<std::string, int>> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    out.emplace_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start), static_cast<int>(start) + 1);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

std::optional<Timestamp> parse_seconds(const std::string& text) {
  if (text.empty()) return std::nullopt;
  const auto dot = text.find('.');
  const std::string whole = text.substr(0, dot), fraction = dot == std::string::npos ? "" : text.substr(dot + 1);
  if (whole.empty() || whole.size() > 9) return std::nullopt;
  for (char c : whole + fraction)
    if (c < '0' || c > '9') return std::nullopt;
  if (dot != std::string::npos && fraction.empty()) return std::nullopt;
  Timestamp ns = std::stoll(whole) * kNanosPerSecond;
  Timestamp scale = kNanosPerSecond / 10;
  for (std::size_t i = 0; i < fraction.size(); ++i) {
    const int digit = fraction[i] - '0';
    if (i < 9) {
      ns += digit * scale;
      scale /= 10;
    } else if (i == 9 && digit >= 5) {
      ns += 1;  // rounded to the nanosecond
    }
  }
  return ns;
}

std::string format_truth_csv(const std::vector<TruthSample>& rows) {
  std::string out;
  for (std::size_t i = 0; i < std::size(kTruthColumns); ++i) out += (i ? "," : "") + std::string(kTruthColumns[i]);
  out += "\n";
  for (const auto& s : rows) {
    const TruthRow& r = s.row;
    out +=
        fmt::format("{},{},{},{},{},{},{}\n", format_seconds(s.t), angle(r.speaker_azimuth_head_deg), angle(r.speaker_elevation_head_deg),
                    angle(r.speaker_azimuth_body_deg), flag(r.speaking), flag(r.in_view), angle(r.head_pan_deg));
  }
  return out;
}

std::vector<TruthSample> read_truth_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open the truth file", path.string()));
  const std::string file = path.string();
  auto fail = [&](int line, int column, const std::string& what) -> std::runtime_error {
    return std::runtime_error(fmt::format("{}:{}:{}: {}", file, line, column, what));
  };
  std::string line;
  if (!std::getline(in, line))
    throw fail(1, 1, "the truth file is empty; it needs the header " + fmt::format("{}", fmt::join(kTruthColumns, ",")));
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 byte-order mark, as some editors write
  const auto header = cells(line);
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < header.size(); ++i) index.emplace(header[i].first, i);
  std::vector<std::string> missing;
  for (const char* c : kTruthColumns)
    if (!index.count(c)) missing.emplace_back(c);
  if (!missing.empty())
    throw fail(1, 1,
               fmt::format("the truth file lacks the column{} {} (conventions.md: {})", missing.size() > 1 ? "s" : "",
                           fmt::join(missing, ", "), fmt::join(kTruthColumns, ",")));
  std::vector<TruthSample> rows;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const auto row = cells(line);
    if (row.size() != header.size()) throw fail(number, 1, fmt::format("the row has {} cells, the header {}", row.size(), header.size()));
    auto cell = [&](const char* name) -> const std::pair<std::string, int>& { return row[index.at(name)]; };
    TruthSample s;
    const auto& t = cell("t");
    auto ns = parse_seconds(t.first);
    if (!ns) throw fail(number, t.second, fmt::format("t must be a time in seconds (a plain decimal ≥ 0), got '{}'", t.first));
    if (!rows.empty() && *ns <= rows.back().t)
      throw fail(number, t.second, fmt::format("times must increase, but t = {} s follows {} s", t.first, format_seconds(rows.back().t)));
    s.t = *ns;
    auto number_cell = [&](const char* name) -> std::optional<double> {
      const auto& [text, column] = cell(name);
      if (text.empty()) return std::nullopt;
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(text.c_str(), &end);
      if (end != text.c_str() + text.size() || errno != 0 || !std::isfinite(v))
        throw fail(number, column, fmt::format("{} must be a number of degrees or empty, got '{}'", name, text));
      if (std::abs(v) > 360)  // every angle here is a direction; beyond a turn it is a unit or column mix-up
        throw fail(number, column, fmt::format("{} must be an angle within ±360 degrees, got {}", name, text));
      return v;
    };
    auto flag_cell = [&](const char* name) -> std::optional<bool> {
      const auto& [text, column] = cell(name);
      if (text.empty()) return std::nullopt;
      if (text == "0" || text == "1") return text == "1";
      throw fail(number, column, fmt::format("{} must be 0, 1 or empty, got '{}'", name, text));
    };
    s.row.speaker_azimuth_head_deg = number_cell("speaker_azimuth_head_deg");
    s.row.speaker_elevation_head_deg = number_cell("speaker_elevation_head_deg");
    s.row.speaker_azimuth_body_deg = number_cell("speaker_azimuth_body_deg");
    s.row.speaking = flag_cell("speaking");
    s.row.in_view = flag_cell("in_view");
    s.row.head_pan_deg = number_cell("head_pan_deg");
    rows.push_back(s);
  }
  return rows;
}

}  // namespace percept::scene
