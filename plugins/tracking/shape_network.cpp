#include "shape_network.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

namespace percept::tracking {

namespace {

constexpr int kWindow = 32;

const cv::HOGDescriptor& window_descriptor() {
  static const cv::HOGDescriptor hog(cv::Size(kWindow, kWindow), cv::Size(16, 16), cv::Size(8, 8), cv::Size(8, 8), 9);
  return hog;
}

}  // namespace

int shape_feature_count() { return static_cast<int>(window_descriptor().getDescriptorSize()); }

cv::Mat prepare_for_shapes(const cv::Mat& bgr, int patch) {
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  // Smoothing of 2 px for an 80-px patch: on val/ the strongest-scoring patch of a dense grid lay on
  // a person in 3% of the night frames without it and 31% with it (config/ksera/README.md).
  cv::GaussianBlur(gray, gray, cv::Size(0, 0), std::max(0.5, patch / 40.0));
  return gray;
}

cv::Mat shape_features(const cv::Mat& prepared, const std::vector<cv::Point2d>& centres, int patch, cv::Point2d nadir) {
  const cv::HOGDescriptor& hog = window_descriptor();
  cv::Mat features(static_cast<int>(centres.size()), shape_feature_count(), CV_32F);
  cv::Mat window;
  std::vector<float> values;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const cv::Point2d c = centres[i];
    // getRotationMatrix2D turns counter-clockwise on screen; the outward direction lies at
    // atan2(dy, dx) clockwise from the x axis (y points down), so a quarter turn more brings it up.
    const double outward_deg = (c == nadir) ? -90.0 : std::atan2(c.y - nadir.y, c.x - nadir.x) * 180.0 / CV_PI;
    cv::Mat m = cv::getRotationMatrix2D(cv::Point2f(static_cast<float>(c.x), static_cast<float>(c.y)), outward_deg + 90.0,
                                        static_cast<double>(kWindow) / patch);
    m.at<double>(0, 2) += kWindow / 2.0 - c.x;
    m.at<double>(1, 2) += kWindow / 2.0 - c.y;
    cv::warpAffine(prepared, window, m, cv::Size(kWindow, kWindow), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    hog.compute(window, values);
    std::copy(values.begin(), values.end(), features.ptr<float>(static_cast<int>(i)));
  }
  return features;
}

cv::Ptr<cv::ml::ANN_MLP> train_shape_network(const cv::Mat& features, const std::vector<float>& labels, int hidden, int iterations) {
  if (features.rows == 0 || features.rows != static_cast<int>(labels.size()))
    throw ShapeNetworkError("training needs one label per patch, got " + std::to_string(features.rows) + " patches and " +
                            std::to_string(labels.size()) + " labels");
  cv::Ptr<cv::ml::ANN_MLP> net = cv::ml::ANN_MLP::create();
  net->setLayerSizes(std::vector<int>{features.cols, hidden, 1});
  net->setActivationFunction(cv::ml::ANN_MLP::SIGMOID_SYM, 1.0, 1.0);
  net->setTrainMethod(cv::ml::ANN_MLP::RPROP);
  net->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, iterations, 1e-6));
  cv::Mat responses(static_cast<int>(labels.size()), 1, CV_32F);
  for (std::size_t i = 0; i < labels.size(); ++i) responses.at<float>(static_cast<int>(i)) = labels[i];
  // A frame holds one or two people and a dozen negatives: weighted equally the network learns to say
  // "no" everywhere, below the cue's detection threshold even on a person. Each class weighs half.
  const auto positives = static_cast<double>(std::count(labels.begin(), labels.end(), 1.0f));
  const auto negatives = static_cast<double>(labels.size()) - positives;
  cv::Mat weights(static_cast<int>(labels.size()), 1, CV_32F);
  for (std::size_t i = 0; i < labels.size(); ++i)
    weights.at<float>(static_cast<int>(i)) =
        static_cast<float>(labels[i] == 1.0f ? 0.5 / std::max(1.0, positives) : 0.5 / std::max(1.0, negatives)) *
        static_cast<float>(labels.size());
  net->train(cv::ml::TrainData::create(features, cv::ml::ROW_SAMPLE, responses, cv::noArray(), cv::noArray(), weights));
  return net;
}

cv::Ptr<cv::ml::ANN_MLP> load_shape_network(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw ShapeNetworkError("the shape network '" + file.string() + "' does not exist");
  cv::Ptr<cv::ml::ANN_MLP> net;
  try {
    net = cv::ml::ANN_MLP::load(file.string());
  } catch (const cv::Exception& e) {
    throw ShapeNetworkError("'" + file.string() + "' is not an OpenCV ANN_MLP model: " + e.msg);
  }
  if (!net || !net->isTrained()) throw ShapeNetworkError("'" + file.string() + "' holds no trained ANN_MLP");
  const cv::Mat layers = net->getLayerSizes();
  const int inputs = layers.total() ? layers.at<int>(0) : 0;
  const int outputs = layers.total() ? layers.at<int>(static_cast<int>(layers.total()) - 1) : 0;
  if (inputs != shape_feature_count() || outputs != 1)
    throw ShapeNetworkError("the network in '" + file.string() + "' has " + std::to_string(inputs) + " inputs and " +
                            std::to_string(outputs) + " outputs, but shape_nn gives it " + std::to_string(shape_feature_count()) +
                            " (the HOG of a 32 x 32 window) and reads 1: retrain it with shape_nn_trainer (config/ksera/README.md)");
  return net;
}

std::vector<double> score_patches(const cv::ml::ANN_MLP& network, const cv::Mat& features) {
  std::vector<double> out(static_cast<std::size_t>(features.rows), 0.0);
  if (features.rows == 0) return out;
  cv::Mat responses;
  network.predict(features, responses);
  for (int i = 0; i < features.rows; ++i)
    out[static_cast<std::size_t>(i)] = std::clamp(static_cast<double>(responses.at<float>(i)), 0.0, 1.0);
  return out;
}

}  // namespace percept::tracking
