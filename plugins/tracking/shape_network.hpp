// The fixed shape cue of KSERA's person localization (seed 001, B2 cue 4): a neural network trained
// offline to tell a person seen from above from everything else, scoring the patch at each particle.
//
// What the network sees: through a ceiling fish-eye an upright person lies along the line from the
// lens's nadir through them, head outward, so each patch is first turned about its centre until that
// line points up the patch; every person then looks alike wherever they stand. The grey frame is
// smoothed in proportion to the patch (night frames carry sensor noise that would otherwise read as
// edges), the turned patch is scaled to a 32 x 32 window and described by its histogram of oriented
// gradients (cv::HOGDescriptor: 8-px cells, 16-px blocks at an 8-px stride, 9 orientations: 324
// values), which is contrast-normalized per block, so a dim person looks like a bright one.
// An OpenCV ml::ANN_MLP (one hidden layer, symmetric sigmoid units) maps them to 1 (person) or 0.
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

// The number of values the network takes per patch.
int shape_feature_count();

// The frame as the features read it: grey, smoothed for patches of side `patch` (once per frame).
cv::Mat prepare_for_shapes(const cv::Mat& bgr, int patch);

// One row of shape_feature_count() values per centre: the patch of side `patch` there, turned so that
// the direction away from `nadir` points up. Patches reaching past the border repeat its pixels.
cv::Mat shape_features(const cv::Mat& prepared, const std::vector<cv::Point2d>& centres, int patch, cv::Point2d nadir);

// Trains a fresh network on rows of features with labels 1 (person) / 0 (other).
cv::Ptr<cv::ml::ANN_MLP> train_shape_network(const cv::Mat& features, const std::vector<float>& labels, int hidden, int iterations);

// Loads a saved network and checks it takes shape_feature_count() inputs and gives one output; the
// error names the file and both layouts.
cv::Ptr<cv::ml::ANN_MLP> load_shape_network(const std::filesystem::path& file);

// The network's score of each row, clipped to [0, 1].
std::vector<double> score_patches(const cv::ml::ANN_MLP& network, const cv::Mat& features);

}  // namespace percept::tracking
