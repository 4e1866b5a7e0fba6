#include "skin_model.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace percept::vision {

SkinModel::SkinModel(const SkinModelParams& params) : params_(params), lut_(256, 256, CV_8U) {
  for (int i = 0; i < 256; ++i) power_[static_cast<std::size_t>(i)] = std::pow(i / 255.0, params_.minkowski_p);
  const double soft = std::max(1, params_.softness);
  for (int cr = 0; cr < 256; ++cr) {
    const int dcr = std::max({0, params_.cr_min - cr, cr - params_.cr_max});
    for (int cb = 0; cb < 256; ++cb) {
      const int dcb = std::max({0, params_.cb_min - cb, cb - params_.cb_max});
      const double outside = std::hypot(dcr, dcb) + std::max(0.0, params_.min_chroma - std::hypot(cr - 128.0, cb - 128.0));
      lut_.at<uchar>(cr, cb) = cv::saturate_cast<uchar>(255.0 * std::max(0.0, 1.0 - outside / soft));
    }
  }
}

std::array<double, 3> SkinModel::white_balance_gains(const cv::Mat& bgr) const {
  std::array<double, 3> gains{1.0, 1.0, 1.0};
  if (!params_.white_balance || bgr.empty()) return gains;
  std::array<double, 3> sum{0, 0, 0};
  for (int r = 0; r < bgr.rows; ++r) {
    const auto* p = bgr.ptr<cv::Vec3b>(r);
    for (int c = 0; c < bgr.cols; ++c)
      for (std::size_t k = 0; k < 3; ++k) sum[k] += power_[p[c][static_cast<int>(k)]];
  }
  const double n = static_cast<double>(bgr.total());
  std::array<double, 3> e{};
  for (std::size_t k = 0; k < 3; ++k) e[k] = std::pow(sum[k] / n, 1.0 / params_.minkowski_p);
  const double grey = (e[0] + e[1] + e[2]) / 3.0;
  // A channel with no light at all (a grey-scale or single-colour scene) is left as it is.
  for (std::size_t k = 0; k < 3; ++k) gains[k] = e[k] > 1e-3 ? std::clamp(grey / e[k], 0.25, 4.0) : 1.0;
  return gains;
}

cv::Mat SkinModel::apply_gains(const cv::Mat& bgr, const std::array<double, 3>& gains) {
  cv::Mat lut(1, 256, CV_8UC3);
  for (int i = 0; i < 256; ++i)
    for (int k = 0; k < 3; ++k) lut.at<cv::Vec3b>(0, i)[k] = cv::saturate_cast<uchar>(i * gains[static_cast<std::size_t>(k)]);
  cv::Mat out;
  cv::LUT(bgr, lut, out);
  return out;
}

cv::Mat SkinModel::likelihood_of_ycrcb(const cv::Mat& ycrcb) const {
  cv::Mat out(ycrcb.size(), CV_8U);
  for (int r = 0; r < ycrcb.rows; ++r) {
    const auto* p = ycrcb.ptr<cv::Vec3b>(r);
    auto* o = out.ptr<uchar>(r);
    for (int c = 0; c < ycrcb.cols; ++c) o[c] = lut_.at<uchar>(p[c][1], p[c][2]);
  }
  return out;
}

cv::Mat SkinModel::likelihood(const cv::Mat& bgr) const {
  cv::Mat balanced = apply_gains(bgr, white_balance_gains(bgr)), ycrcb;
  cv::cvtColor(balanced, ycrcb, cv::COLOR_BGR2YCrCb);
  return likelihood_of_ycrcb(ycrcb);
}

}  // namespace percept::vision
