#include "eval_plots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <stdexcept>

namespace percept::cli {

namespace {

constexpr int kWidth = 900, kHeight = 440, kLeft = 70, kRight = 170, kTop = 60, kBottom = 50;
const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225);
constexpr auto kFont = cv::FONT_HERSHEY_SIMPLEX;

void text(cv::Mat& m, const std::string& s, cv::Point p, double scale = 0.42) { cv::putText(m, s, p, kFont, scale, kInk, 1, cv::LINE_AA); }

// Axes with 5 horizontal grid lines from y_min to y_max; returns the plot rectangle.
cv::Rect axes(cv::Mat& m, const std::string& title, const std::string& x_label, const std::string& y_label, double y_min, double y_max) {
  const cv::Rect r(kLeft, kTop, kWidth - kLeft - kRight, kHeight - kTop - kBottom);
  text(m, title, cv::Point(10, 22), 0.55);
  const int steps =
      std::fmod(y_max - y_min, 30.0) == 0 && y_max - y_min >= 90 ? static_cast<int>((y_max - y_min) / 30) : 5;  // degrees by 30
  for (int i = 0; i <= steps; ++i) {
    const int y = r.y + r.height - i * r.height / steps;
    cv::line(m, cv::Point(r.x, y), cv::Point(r.x + r.width, y), kGrid);
    text(m, fmt::format("{:g}", y_min + (y_max - y_min) * i / steps), cv::Point(8, y + 4));
  }
  cv::rectangle(m, r, kInk);
  text(m, x_label, cv::Point(r.x + r.width / 2 - 40, kHeight - 12));
  text(m, y_label, cv::Point(8, kTop - 12));
  return r;
}

}  // namespace

cv::Scalar palette(std::size_t i) {
  static const cv::Scalar colours[] = {{180, 119, 31}, {14, 127, 255},  {44, 160, 44},   {40, 39, 214},  {189, 103, 148},
                                       {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23}};
  return colours[i % (sizeof(colours) / sizeof(colours[0]))];
}

cv::Mat line_plot(const PlotSpec& spec) {
  cv::Mat m(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Rect r = axes(m, spec.title, spec.x_label, spec.y_label, spec.y_min, spec.y_max);
  double x_min = INFINITY, x_max = -INFINITY;
  for (const auto& s : spec.series)
    for (double x : s.x) x_min = std::min(x_min, x), x_max = std::max(x_max, x);
  if (!std::isfinite(x_min)) x_min = 0, x_max = 1;
  if (x_max <= x_min) x_max = x_min + 1;
  for (int i = 0; i <= 5; ++i)
    text(m, fmt::format("{:g}", std::round(10 * (x_min + (x_max - x_min) * i / 5)) / 10),
         cv::Point(r.x + i * r.width / 5 - 10, r.y + r.height + 16));
  auto to_px = [&](double x, double y) {
    const double fy = std::clamp((y - spec.y_min) / (spec.y_max - spec.y_min), 0.0, 1.0);
    return cv::Point(r.x + static_cast<int>(std::lround((x - x_min) / (x_max - x_min) * r.width)),
                     r.y + r.height - static_cast<int>(std::lround(fy * r.height)));
  };
  for (std::size_t k = 0; k < spec.series.size(); ++k) {
    const Series& s = spec.series[k];
    std::optional<cv::Point> previous;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.y[i])) {
        previous.reset();
        continue;
      }
      const cv::Point p = to_px(s.x[i], s.y[i]);
      if (s.points)
        cv::circle(m, p, 3, s.colour, cv::FILLED, cv::LINE_AA);
      else if (previous)
        cv::line(m, *previous, p, s.colour, 2, cv::LINE_AA);
      previous = p;
    }
    const int ly = kTop + 14 + 20 * static_cast<int>(k);
    cv::line(m, cv::Point(kWidth - kRight + 12, ly - 4), cv::Point(kWidth - kRight + 32, ly - 4), s.colour, 3);
    text(m, s.name, cv::Point(kWidth - kRight + 38, ly));
  }
  return m;
}

cv::Mat bar_chart(const std::string& title, const std::string& y_label, double y_max, const std::vector<std::string>& groups,
                  const std::vector<std::string>& series, const std::vector<std::vector<double>>& values) {
  cv::Mat m(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Rect r = axes(m, title, "", y_label, 0, y_max);
  const int group_w = r.width / std::max<int>(1, static_cast<int>(groups.size()));
  const int bar_w = std::max(2, (group_w - 10) / std::max<int>(1, static_cast<int>(series.size())));
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const int gx = r.x + static_cast<int>(g) * group_w + 5;
    for (std::size_t s = 0; s < series.size(); ++s) {
      const double v = values[g][s];
      if (!std::isfinite(v)) continue;
      const int h = static_cast<int>(std::lround(std::clamp(v / y_max, 0.0, 1.0) * r.height));
      cv::rectangle(m, cv::Rect(gx + static_cast<int>(s) * bar_w, r.y + r.height - h, bar_w - 1, h), palette(s), cv::FILLED);
    }
    std::string label = groups[g].size() > 18 ? groups[g].substr(0, 17) + "~" : groups[g];
    text(m, label, cv::Point(gx, r.y + r.height + 16), 0.36);
  }
  for (std::size_t s = 0; s < series.size(); ++s) {
    const int ly = kTop + 14 + 20 * static_cast<int>(s);
    cv::rectangle(m, cv::Rect(kWidth - kRight + 12, ly - 10, 20, 10), palette(s), cv::FILLED);
    text(m, series[s], cv::Point(kWidth - kRight + 38, ly));
  }
  return m;
}

void write_png(const cv::Mat& image, const std::filesystem::path& file) {
  if (!cv::imwrite(file.string(), image)) throw std::runtime_error(fmt::format("cannot write '{}'", file.string()));
}

std::string png_base64(const cv::Mat& image) {
  std::vector<std::uint8_t> bytes;
  cv::imencode(".png", image, bytes);
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t n = (std::uint32_t{bytes[i]} << 16) | (i + 1 < bytes.size() ? std::uint32_t{bytes[i + 1]} << 8 : 0) |
                            (i + 2 < bytes.size() ? std::uint32_t{bytes[i + 2]} : 0);
    out += table[(n >> 18) & 63];
    out += table[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? table[n & 63] : '=';
  }
  return out;
}

}  // namespace percept::cli
