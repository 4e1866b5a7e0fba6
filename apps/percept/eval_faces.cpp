#include "eval_faces.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "csv_cells.hpp"
#include "scene/truth_csv.hpp"

namespace percept::cli {

namespace {

struct Box {
  double x = 0, y = 0, w = 0, h = 0, score = 0;
};

double iou(const Box& a, const Box& b) {
  const double ix = std::max(0.0, std::min(a.x + a.w, b.x + b.w) - std::max(a.x, b.x));
  const double iy = std::max(0.0, std::min(a.y + a.h, b.y + b.h) - std::max(a.y, b.y));
  const double inter = ix * iy, uni = a.w * a.h + b.w * b.h - inter;
  return uni > 0 ? inter / uni : 0.0;
}

// Rows of a CSV file as named numeric columns; `key` is read as text and passed to `on_row` with
// the line number and the key's column, for the caller to map onto a frame.
template <typename OnRow>
void read_boxes(const std::filesystem::path& path, const std::string& key, const char* const (&columns)[4], OnRow on_row) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open it", path.string()));
  auto fail = [&](int line, int column, const std::string& what) {
    return std::runtime_error(fmt::format("{}:{}:{}: {}", path.string(), line, column, what));
  };
  std::string line;
  // csv_sink writes its header with the first row: an empty file is one without rows.
  if (!std::getline(in, line)) return;
  const auto header = csv_cells(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col.emplace(header[i].first, i);
  std::vector<std::string> required{key, columns[0], columns[1], columns[2], columns[3]};
  for (const auto& r : required)
    if (!col.count(r)) throw fail(1, 1, fmt::format("no `{}` column (expected {})", r, fmt::join(required, ", ")));
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const auto cells = csv_cells(line);
    if (cells.size() != header.size())
      throw fail(number, 1, fmt::format("the row has {} cells, the header {}", cells.size(), header.size()));
    auto number_at = [&](const std::string& name) {
      const auto& cell = cells[col.at(name)];
      char* end = nullptr;
      const double v = std::strtod(cell.first.c_str(), &end);
      if (end == cell.first.c_str() || *end != '\0' || !std::isfinite(v))
        throw fail(number, cell.second, fmt::format("{} must be a number, got '{}'", name, cell.first));
      return v;
    };
    Box b{number_at(columns[0]), number_at(columns[1]), number_at(columns[2]), number_at(columns[3]), 0};
    if (col.count("score")) b.score = number_at("score");
    const auto& k = cells[col.at(key)];
    on_row(b, k.first, number, k.second, fail);
  }
}

}  // namespace

double FaceScore::recall() const { return true_faces ? static_cast<double>(matched) / true_faces : NAN; }
double FaceScore::precision() const { return detections ? static_cast<double>(matched) / detections : NAN; }
void FaceScore::add(const FaceScore& o) {
  frames += o.frames;
  true_faces += o.true_faces;
  detections += o.detections;
  matched += o.matched;
}

std::string face_score_markdown(const FaceScore& s, double min_iou) {
  auto pct = [](double v) { return std::isfinite(v) ? fmt::format("{:.1f}%", 100 * v) : std::string("-"); };
  return fmt::format(
      "Face detections against faces.csv (one-to-one, IoU ≥ {}):\n\n| frames | true faces | detections | matched | recall | "
      "precision |\n|---:|---:|---:|---:|---:|---:|\n| {} | {} | {} | {} | {} | {} |\n",
      min_iou, s.frames, s.true_faces, s.detections, s.matched, pct(s.recall()), pct(s.precision()));
}

std::string face_score_csv(const FaceScore& s) {
  auto num = [](double v) { return std::isfinite(v) ? fmt::format("{:.6f}", v) : std::string(); };
  return fmt::format("frames,true_faces,detections,matched,recall,precision\n{},{},{},{},{},{}\n", s.frames, s.true_faces, s.detections,
                     s.matched, num(s.recall()), num(s.precision()));
}

FaceScore score_faces(const std::filesystem::path& detections_csv, const std::filesystem::path& recording, double min_iou) {
  const auto truth = scene::read_truth_csv(recording / "truth.csv");
  std::map<Timestamp, std::size_t> frame_at;
  for (std::size_t k = 0; k < truth.size(); ++k) frame_at.emplace(truth[k].t, k);
  std::vector<std::vector<Box>> faces(truth.size()), found(truth.size());
  static const char* const kFaceColumns[4] = {"x", "y", "w", "h"};
  read_boxes(recording / "faces.csv", "frame", kFaceColumns, [&](const Box& b, const std::string& key, int line, int column, auto fail) {
    char* end = nullptr;
    const long frame = std::strtol(key.c_str(), &end, 10);
    if (end == key.c_str() || *end != '\0' || frame < 0 || static_cast<std::size_t>(frame) >= faces.size())
      throw fail(line, column, fmt::format("frame must be a video frame 0..{} (the rows of truth.csv), got '{}'", faces.size() - 1, key));
    faces[static_cast<std::size_t>(frame)].push_back(b);
  });
  static const char* const kDetectionColumns[4] = {"x", "y", "width", "height"};
  read_boxes(detections_csv, "t", kDetectionColumns, [&](const Box& b, const std::string& key, int line, int column, auto fail) {
    const auto t = scene::parse_seconds(key);
    if (!t) throw fail(line, column, fmt::format("t must be a time in seconds, got '{}'", key));
    // Containers may round frame times to the millisecond: the nearest frame within 2 ms is the one.
    if (frame_at.empty()) throw fail(line, column, "truth.csv has no video frames to match detections with");
    auto it = frame_at.lower_bound(*t);
    if (it == frame_at.end() || (it != frame_at.begin() && *t - std::prev(it)->first < it->first - *t)) it = std::prev(it);
    if (std::abs(it->first - *t) > 2'000'000)
      throw fail(line, column, fmt::format("t = {} s is the time of no video frame in truth.csv", key));
    found[it->second].push_back(b);
  });
  FaceScore score;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    ++score.frames;
    score.true_faces += static_cast<int>(faces[k].size());
    score.detections += static_cast<int>(found[k].size());
    std::stable_sort(found[k].begin(), found[k].end(), [](const Box& a, const Box& b) { return a.score > b.score; });
    std::vector<bool> taken(faces[k].size(), false);
    for (const Box& d : found[k]) {
      int best = -1;
      double best_iou = min_iou;
      for (std::size_t f = 0; f < faces[k].size(); ++f) {
        const double o = iou(d, faces[k][f]);
        if (!taken[f] && o >= best_iou) best = static_cast<int>(f), best_iou = o;
      }
      if (best >= 0) taken[static_cast<std::size_t>(best)] = true, ++score.matched;
    }
  }
  return score;
}

}  // namespace percept::cli
