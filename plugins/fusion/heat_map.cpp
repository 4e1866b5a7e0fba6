#include "heat_map.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace percept::fusion {

void write_heat_map(const Matrix& table, const std::vector<double>& edges_deg, const std::string& title, const std::filesystem::path& png) {
  const int n = static_cast<int>(table.size()), cell = 24, left = 70, top = 50, legend = 60;
  cv::Mat canvas(top + n * cell + 50, left + n * cell + legend + 20, CV_8UC3, cv::Scalar(255, 255, 255));
  double peak = 0;
  for (const auto& row : table)
    for (double v : row) peak = std::max(peak, v);
  cv::Mat values(n, n, CV_8UC1);
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < n; ++i) values.at<std::uint8_t>(k, i) = static_cast<std::uint8_t>(peak > 0 ? 255.0 * table[k][i] / peak + 0.5 : 0);
  cv::Mat big, colour;
  cv::resize(values, big, cv::Size(n * cell, n * cell), 0, 0, cv::INTER_NEAREST);
  cv::applyColorMap(big, colour, cv::COLORMAP_VIRIDIS);
  colour.copyTo(canvas(cv::Rect(left, top, n * cell, n * cell)));
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  const cv::Scalar ink(0, 0, 0);
  cv::putText(canvas, title, cv::Point(10, 22), font, 0.55, ink, 1, cv::LINE_AA);
  const int step = std::max(1, n / 6);
  for (int i = 0; i <= n; i += step) {
    const std::string label = fmt::format("{:g}", edges_deg[static_cast<std::size_t>(i)]);
    cv::putText(canvas, label, cv::Point(left + i * cell - 8, top + n * cell + 16), font, 0.4, ink, 1, cv::LINE_AA);
    cv::putText(canvas, label, cv::Point(left - 34, top + i * cell + 4), font, 0.4, ink, 1, cv::LINE_AA);
  }
  cv::putText(canvas, "histogram bin (deg)", cv::Point(left + n * cell / 2 - 70, top + n * cell + 38), font, 0.45, ink, 1, cv::LINE_AA);
  cv::putText(canvas, "true", cv::Point(5, top + n * cell / 2), font, 0.45, ink, 1, cv::LINE_AA);
  // The colour scale, 0 at the bottom, the largest entry at the top.
  const int lx = left + n * cell + 20;
  for (int y = 0; y < n * cell; ++y) {
    cv::Mat px(1, 1, CV_8UC1, cv::Scalar(255 - 255 * y / (n * cell - 1)));
    cv::Mat c;
    cv::applyColorMap(px, c, cv::COLORMAP_VIRIDIS);
    cv::line(canvas, cv::Point(lx, top + y), cv::Point(lx + 14, top + y), cv::Scalar(c.at<cv::Vec3b>(0, 0)));
  }
  cv::putText(canvas, fmt::format("{:.2f}", peak), cv::Point(lx - 4, top - 6), font, 0.4, ink, 1, cv::LINE_AA);
  cv::putText(canvas, "0", cv::Point(lx + 2, top + n * cell + 16), font, 0.4, ink, 1, cv::LINE_AA);
  std::error_code ec;
  if (png.has_parent_path()) std::filesystem::create_directories(png.parent_path(), ec);
  if (!cv::imwrite(png.string(), canvas)) throw std::runtime_error(fmt::format("cannot write the heat map '{}'", png.string()));
}

}  // namespace percept::fusion
