// The pictures of `percept eval` and `percept compare`, drawn with plain OpenCV: a line/point plot
// (error over time, estimate vs truth) and a grouped bar chart (a metric per condition and variant),
// plus PNG bytes as base64 for the self-contained HTML report.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace percept::cli {

struct Series {
  std::string name;
  std::vector<double> x, y;  // NaN y: a gap
  cv::Scalar colour;
  bool points = false;  // points instead of a line
};

struct PlotSpec {
  std::string title, x_label, y_label;
  double y_min = 0, y_max = 1;
  std::vector<Series> series;
};

cv::Mat line_plot(const PlotSpec& spec);
// values[g][s]: group g (a condition), series s (a variant); NaN leaves the bar out.
cv::Mat bar_chart(const std::string& title, const std::string& y_label, double y_max, const std::vector<std::string>& groups,
                  const std::vector<std::string>& series, const std::vector<std::vector<double>>& values);

// A distinct colour per index (BGR).
cv::Scalar palette(std::size_t i);
void write_png(const cv::Mat& image, const std::filesystem::path& file);
std::string png_base64(const cv::Mat& image);

}  // namespace percept::cli
