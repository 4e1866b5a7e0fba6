// The fixed shape cue of KSERA's person localization (seed 001, B2 cue 4): a neural network trained
// offline to tell a person seen from above from everything else, scoring the patch at each particle.
// An OpenCV ml::ANN_MLP (one hidden layer, sigmoid units) on the patch shrunk to side x side grey
// pixels, each patch standardized (zero mean, unit variance) so that the network sees shape rather
// than brightness. Output 1: person, 0: not.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace percept::tracking {

class ShapeNetworkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ShapeNetworkLayout {
  int side = 12;    // the patch is resampled to side x side inputs
  int hidden = 16;  // units of the hidden layer
};

// The features of many patches of one frame, one row (side x side CV_32F values) each: the grey frame
// is shrunk once by side/patch (shrink_for_patches) so that each patch is a plain side x side crop at
// its top-left corner scaled alike. Training and scoring both go through these two functions.
cv::Mat shrink_for_patches(const cv::Mat& bgr, int patch, int side);
std::vector<cv::Point> shrunk_corners(const std::vector<cv::Rect>& patches, int patch, int side);
cv::Mat shrunk_patch_features(const cv::Mat& shrunk_gray, const std::vector<cv::Point>& top_left, int side);

// Trains a fresh network on rows of features with labels 1 (person) / 0 (other).
cv::Ptr<cv::ml::ANN_MLP> train_shape_network(const cv::Mat& features, const std::vector<float>& labels, const ShapeNetworkLayout& layout,
                                             int iterations);

// Loads a saved network and checks it has side*side inputs and one output; the error names the file
// and both layouts.
cv::Ptr<cv::ml::ANN_MLP> load_shape_network(const std::filesystem::path& file, int side);

// The network's score of each row, clipped to [0, 1].
std::vector<double> score_patches(const cv::ml::ANN_MLP& network, const cv::Mat& features);

}  // namespace percept::tracking
