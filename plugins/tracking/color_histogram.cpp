#include "color_histogram.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace percept::tracking {

namespace {

int bin_of(const cv::Vec3b& hsv, const HsBins& bins) {
  if (hsv[1] < bins.min_saturation || hsv[2] < bins.min_value) return bins.count() - 1;
  const int h = std::min(bins.hue - 1, hsv[0] * bins.hue / 180);  // OpenCV's 8-bit hue is 0..179
  const int s = std::min(bins.saturation - 1, (hsv[1] - bins.min_saturation) * bins.saturation / (256 - bins.min_saturation));
  return h * bins.saturation + s;
}

}  // namespace

cv::Mat hs_bin_image(const cv::Mat& bgr, const HsBins& bins) {
  if (bgr.type() != CV_8UC3) throw std::invalid_argument("the colour memory needs an 8-bit BGR image");
  if (bins.count() > 255) throw std::invalid_argument("at most 254 hue x saturation bins");
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  cv::Mat out(bgr.size(), CV_8U);
  for (int r = 0; r < hsv.rows; ++r) {
    const auto* in = hsv.ptr<cv::Vec3b>(r);
    auto* o = out.ptr<uchar>(r);
    for (int c = 0; c < hsv.cols; ++c) o[c] = static_cast<uchar>(bin_of(in[c], bins));
  }
  return out;
}

std::vector<float> patch_histogram(const cv::Mat& bin_image, const cv::Rect& patch, int bin_count) {
  std::vector<float> h(static_cast<std::size_t>(bin_count), 0.0f);
  for (int r = patch.y; r < patch.y + patch.height; ++r) {
    const uchar* row = bin_image.ptr<uchar>(r);
    for (int c = patch.x; c < patch.x + patch.width; ++c) h[row[c]] += 1.0f;
  }
  const float n = static_cast<float>(patch.area());
  for (float& v : h) v /= n;
  return h;
}

double bhattacharyya_coefficient(const std::vector<float>& p, const std::vector<float>& q) {
  if (p.size() != q.size()) throw std::invalid_argument("histograms of different sizes");
  double bc = 0;
  for (std::size_t i = 0; i < p.size(); ++i) bc += std::sqrt(static_cast<double>(p[i]) * q[i]);
  return std::min(bc, 1.0);
}

double bhattacharyya_similarity(const std::vector<float>& p, const std::vector<float>& q, double sigma) {
  const double d2 = 1.0 - bhattacharyya_coefficient(p, q);
  return std::exp(-d2 / (2 * sigma * sigma));
}

void ColorMemory::learn(const std::vector<float>& histogram) {
  if (model_.empty()) {
    model_ = histogram;
    return;
  }
  for (std::size_t i = 0; i < model_.size(); ++i) model_[i] = static_cast<float>((1 - rate_) * model_[i] + rate_ * histogram[i]);
}

std::vector<float> histogram_of_colours(const std::vector<cv::Vec3b>& bgr, const HsBins& bins) {
  if (bgr.empty()) return {};
  cv::Mat row(1, static_cast<int>(bgr.size()), CV_8UC3);
  for (std::size_t i = 0; i < bgr.size(); ++i) row.at<cv::Vec3b>(0, static_cast<int>(i)) = bgr[i];
  return patch_histogram(hs_bin_image(row, bins), cv::Rect(0, 0, row.cols, 1), bins.count());
}

}  // namespace percept::tracking
