// The skin-colour model of the proto-object saliency (algorithms.md §A4), chosen to hold under daylight
// and under dim warm artificial light (README.md, "Skin model", has the measurements):
//   1. shades-of-grey white balance (Finlayson & Trezzi 2004, Minkowski norm p = 6): the illuminant
//      of each channel is (mean x^p)^(1/p), and each channel is scaled so that the three agree;
//   2. the fixed Cr/Cb box of Chai & Ngan (1999) in YCrCb, Cr ∈ [133, 173], Cb ∈ [77, 127], with a
//      linear fall-off of `softness` levels outside it, so that the likelihood is graded (0–255).
// Without step 1 the box marks 56% of the background as skin under a warm cast (a white wall turns
// orange); with it the face recall stays at 0.88–0.95 and the background rate at 0.14–0.20.
#pragma once

#include <array>
#include <opencv2/core.hpp>

namespace percept::vision {

struct SkinModelParams {
  bool white_balance = true;
  double minkowski_p = 6.0;
  int cr_min = 133, cr_max = 173, cb_min = 77, cb_max = 127;
  int softness = 8;        // levels of Cr/Cb over which the likelihood falls from 255 to 0 outside the box
  double min_chroma = 12;  // distance of (Cr, Cb) from neutral (128, 128) below which nothing is skin (whites, greys)
};

class SkinModel {
 public:
  explicit SkinModel(const SkinModelParams& params = {});

  // Per-channel gains (B, G, R) that white-balance `bgr` (all 1 when white balance is off).
  std::array<double, 3> white_balance_gains(const cv::Mat& bgr) const;
  // `bgr` scaled by `gains`, saturated (CV_8UC3).
  static cv::Mat apply_gains(const cv::Mat& bgr, const std::array<double, 3>& gains);
  // Skin likelihood 0–255 (CV_8U) of a YCrCb image that is already white-balanced.
  cv::Mat likelihood_of_ycrcb(const cv::Mat& ycrcb) const;
  // Both steps on a BGR image: white balance, YCrCb, likelihood.
  cv::Mat likelihood(const cv::Mat& bgr) const;

  const SkinModelParams& params() const { return params_; }

 private:
  SkinModelParams params_;
  std::array<double, 256> power_{};  // (x/255)^p
  cv::Mat lut_;                      // 256×256 CV_8U, row Cr, column Cb
};

}  // namespace percept::vision
