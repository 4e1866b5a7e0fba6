#include "mot_file.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

namespace percept::tracking {

namespace {

constexpr const char* kColumns[] = {"frame", "id", "left", "top", "width", "height", "conf", "x", "y", "z"};
constexpr std::size_t kRequired = 6, kKnown = 10;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

class LineParser {
 public:
  LineParser(const std::string& name, int line_number, std::string_view line) : name_(name), number_(line_number), line_(line) {}

  [[noreturn]] void fail(const std::string& what) const { throw MotFormatError(fmt::format("{}:{}: {}", name_, number_, what)); }

  MotRow parse() const {
    const std::vector<std::string_view> fields = split_fields(line_);
    if (fields.size() < kRequired)
      fail(fmt::format("expected at least {} comma-separated numbers (frame,id,left,top,width,height[,conf,x,y,z]), got {}: '{}'",
                       kRequired, fields.size(), line_));
    std::vector<double> values;
    for (std::size_t i = 0; i < fields.size(); ++i) values.push_back(number(i, fields[i]));
    MotRow row;
    row.frame = whole(0, fields[0], values[0]);
    row.id = whole(1, fields[1], values[1]);
    if (row.frame < 1) fail(fmt::format("frame must be 1 or more (MOTChallenge counts frames from 1), got '{}'", fields[0]));
    row.box = Box{values[2], values[3], values[4], values[5]};
    if (row.box.width < 0) fail(fmt::format("width must not be negative, got '{}'", fields[4]));
    if (row.box.height < 0) fail(fmt::format("height must not be negative, got '{}'", fields[5]));
    if (values.size() > 6) row.confidence = values[6];
    if (values.size() > 7) row.x = values[7];
    if (values.size() > 8) row.y = values[8];
    if (values.size() > 9) row.z = values[9];
    return row;
  }

 private:
  std::string column(std::size_t i) const {
    return i < kKnown ? fmt::format("field {} ({})", i + 1, kColumns[i]) : fmt::format("field {}", i + 1);
  }

  double number(std::size_t i, std::string_view text) const {
    double v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty()) fail(fmt::format("{} is empty; expected a number", column(i)));
    if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v))
      fail(fmt::format("{}: expected a number, got '{}'", column(i), text));
    return v;
  }

  int whole(std::size_t i, std::string_view text, double v) const {
    if (v != std::floor(v) || std::fabs(v) > 1e9) fail(fmt::format("{}: expected a whole number, got '{}'", column(i), text));
    return static_cast<int>(v);
  }

  const std::string& name_;
  int number_;
  std::string_view line_;
};

}  // namespace

std::vector<MotRow> parse_mot(std::string_view text, const std::string& name) {
  std::vector<MotRow> rows;
  std::map<std::pair<int, int>, int> first_line;  // (frame, id) -> line number
  int number = 0;
  for (std::size_t start = 0; start < text.size();) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = trim(text.substr(start, end - start));
    start = end + 1;
    ++number;
    if (line.empty()) continue;
    const LineParser parser(name, number, line);
    MotRow row = parser.parse();
    const auto [it, inserted] = first_line.emplace(std::make_pair(row.frame, row.id), number);
    if (!inserted) parser.fail(fmt::format("id {} appears twice in frame {} (first on line {})", row.id, row.frame, it->second));
    rows.push_back(row);
  }
  return rows;
}

std::vector<MotRow> read_mot_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MotFormatError(fmt::format("cannot read the MOTChallenge file '{}'", path));
  std::stringstream text;
  text << in.rdbuf();
  std::string content = text.str();
  if (content.rfind("\xEF\xBB\xBF", 0) == 0) content.erase(0, 3);  // a UTF-8 byte-order mark, as some editors write
  return parse_mot(content, path);
}

std::string format_mot_row(const MotRow& r) {
  return fmt::format("{},{},{},{},{},{},{},{},{},{}", r.frame, r.id, r.box.x, r.box.y, r.box.width, r.box.height, r.confidence, r.x, r.y,
                     r.z);
}

std::optional<FloorPosition> floor_position(const MotRow& r) {
  if (r.x == -1 && r.y == -1 && r.z == -1) return std::nullopt;
  return FloorPosition{r.x, r.y};
}

MotRow mot_row_of(int frame, const Track& t) {
  MotRow r{frame, t.id, t.box, t.confidence};
  if (t.floor) r.x = t.floor->x, r.y = t.floor->y, r.z = 0;
  return r;
}

Track track_of(const MotRow& r) { return Track{r.id, r.box, r.confidence, floor_position(r)}; }

MotFrames group_by_frame(const std::vector<MotRow>& rows) {
  MotFrames frames;
  for (const MotRow& r : rows) frames[r.frame].push_back(r);
  return frames;
}

Timestamp mot_frame_time(int frame, double fps) { return seconds_to_ns((frame - 1) / fps); }

int mot_frame_at(Timestamp t, double fps) { return static_cast<int>(std::llround(ns_to_seconds(t) * fps)) + 1; }

double mot_frame_offset(Timestamp t, double fps) {
  const double f = ns_to_seconds(t) * fps;
  return f - std::round(f);
}

}  // namespace percept::tracking
