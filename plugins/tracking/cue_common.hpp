// What every KSERA cue (seed 001, B2) shares: the image patch at a particle, O(1) sums over patches
// through an integral image, and the cue's detection level, which rises while the cue keeps
// detecting and is capped (B2: "a cue's value rises while it keeps detecting the person, up to a
// maximum").
#pragma once

#include <algorithm>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>

namespace percept::tracking {

// The patch x patch square centred on (x, y), shifted to lie inside the image (a particle at the
// border still sees a whole patch). Throws std::invalid_argument when the image is smaller than it.
inline cv::Rect patch_at(double x, double y, int patch, cv::Size image) {
  if (patch < 1 || image.width < patch || image.height < patch)
    throw std::invalid_argument("the image (" + std::to_string(image.width) + "x" + std::to_string(image.height) +
                                ") is smaller than the patch (" + std::to_string(patch) + "x" + std::to_string(patch) + ")");
  const int left = std::clamp(static_cast<int>(std::lround(x)) - patch / 2, 0, image.width - patch);
  const int top = std::clamp(static_cast<int>(std::lround(y)) - patch / 2, 0, image.height - patch);
  return {left, top, patch, patch};
}

// The sum over `r` of the image whose integral (cv::integral, CV_64F or CV_32S) is `sum`.
template <class T>
double sum_over(const cv::Mat& integral, const cv::Rect& r) {
  return static_cast<double>(integral.at<T>(r.y + r.height, r.x + r.width) - integral.at<T>(r.y, r.x + r.width) -
                             integral.at<T>(r.y + r.height, r.x) + integral.at<T>(r.y, r.x));
}

// The level a cue's similarity is multiplied by: +rise each frame the cue detects its target (its
// best similarity reaches `threshold`), -fall each frame it does not, within [0, cap].
class DetectionLevel {
 public:
  DetectionLevel(double rise, double fall, double cap, double threshold, double initial = 0.0)
      : rise_(rise), fall_(fall), cap_(cap), threshold_(threshold), level_(std::clamp(initial, 0.0, cap)) {}
  double update(double best_similarity) {
    level_ = std::clamp(level_ + (best_similarity >= threshold_ ? rise_ : -fall_), 0.0, cap_);
    return level_;
  }
  double level() const { return level_; }

 private:
  double rise_, fall_, cap_, threshold_, level_;
};

}  // namespace percept::tracking
