// The colour memory of KSERA's person localization (seed 001, B2 cue 1): a colour histogram of the
// target, adapted online, compared with the patch at each particle by the Bhattacharyya distance.
//
// Colour space: hue and saturation of HSV, without the value channel. A light switched on or off, or
// the sun through a window, scales the brightness of a surface far more than its chromaticity, and V
// is exactly that scale; H and S of the same cloth stay put. Pixels too grey for their hue to mean
// anything (saturation below `min_saturation`, or too dark) share one "achromatic" bin, so a white
// robot or a grey floor still has a histogram.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace percept::tracking {

struct HsBins {
  int hue = 16, saturation = 8;
  int min_saturation = 40;                            // of 255: below it a pixel's hue is noise
  int min_value = 30;                                 // of 255: below it (shadow, night) hue and saturation are noise
  int count() const { return hue * saturation + 1; }  // the last bin is the achromatic one
};

// Each pixel's bin index (CV_8U or CV_16U; one conversion per frame, then patches only count).
cv::Mat hs_bin_image(const cv::Mat& bgr, const HsBins& bins);

// The normalized histogram of `bin_image` over `patch` (sums to 1).
std::vector<float> patch_histogram(const cv::Mat& bin_image, const cv::Rect& patch, int bin_count);

// Bhattacharyya coefficient sum sqrt(p q) of two normalized histograms (1: identical, 0: disjoint).
double bhattacharyya_coefficient(const std::vector<float>& p, const std::vector<float>& q);

// The similarity a particle scores: exp(-d^2 / (2 sigma^2)) with d = sqrt(1 - coefficient), the
// Bhattacharyya distance (Nummiaro et al.'s colour particle filter uses the same kernel).
double bhattacharyya_similarity(const std::vector<float>& p, const std::vector<float>& q, double sigma);

// The memory: empty until it first learns; then each learn() blends the new histogram in with
// `rate` (an exponential forgetting of old appearance).
class ColorMemory {
 public:
  explicit ColorMemory(double rate) : rate_(rate) {}
  bool empty() const { return model_.empty(); }
  const std::vector<float>& model() const { return model_; }
  void learn(const std::vector<float>& histogram);

 private:
  double rate_;
  std::vector<float> model_;
};

// The histogram of a list of BGR colours (a target whose appearance is known in advance: the robot).
std::vector<float> histogram_of_colours(const std::vector<cv::Vec3b>& bgr, const HsBins& bins);

}  // namespace percept::tracking
