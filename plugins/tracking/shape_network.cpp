#include "shape_network.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace percept::tracking {

namespace {

void standardize(cv::Mat row) {
  cv::Scalar mean, stddev;
  cv::meanStdDev(row, mean, stddev);
  row -= mean[0];
  row /= std::max(stddev[0], 1.0);  // a flat patch stays flat instead of amplifying noise
}

}  // namespace

cv::Mat shrink_for_patches(const cv::Mat& bgr, int patch, int side) {
  const double scale = static_cast<double>(side) / patch;
  cv::Mat gray, shrunk;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  cv::resize(gray, shrunk, cv::Size(), scale, scale, cv::INTER_AREA);
  return shrunk;
}

std::vector<cv::Point> shrunk_corners(const std::vector<cv::Rect>& patches, int patch, int side) {
  const double scale = static_cast<double>(side) / patch;
  std::vector<cv::Point> out;
  out.reserve(patches.size());
  for (const cv::Rect& r : patches) out.emplace_back(static_cast<int>(r.x * scale), static_cast<int>(r.y * scale));
  return out;
}

cv::Mat shrunk_patch_features(const cv::Mat& shrunk_gray, const std::vector<cv::Point>& top_left, int side) {
  cv::Mat features(static_cast<int>(top_left.size()), side * side, CV_32F);
  for (std::size_t i = 0; i < top_left.size(); ++i) {
    const cv::Point p(std::clamp(top_left[i].x, 0, shrunk_gray.cols - side), std::clamp(top_left[i].y, 0, shrunk_gray.rows - side));
    cv::Mat row = features.row(static_cast<int>(i));
    shrunk_gray(cv::Rect(p.x, p.y, side, side)).clone().reshape(1, 1).convertTo(row, CV_32F);
    standardize(row);
  }
  return features;
}

cv::Ptr<cv::ml::ANN_MLP> train_shape_network(const cv::Mat& features, const std::vector<float>& labels, const ShapeNetworkLayout& layout,
                                             int iterations) {
  if (features.rows == 0 || features.rows != static_cast<int>(labels.size()))
    throw ShapeNetworkError("training needs one label per patch, got " + std::to_string(features.rows) + " patches and " +
                            std::to_string(labels.size()) + " labels");
  cv::Ptr<cv::ml::ANN_MLP> net = cv::ml::ANN_MLP::create();
  net->setLayerSizes(std::vector<int>{features.cols, layout.hidden, 1});
  net->setActivationFunction(cv::ml::ANN_MLP::SIGMOID_SYM, 1.0, 1.0);
  net->setTrainMethod(cv::ml::ANN_MLP::RPROP);
  net->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, iterations, 1e-6));
  cv::Mat responses(static_cast<int>(labels.size()), 1, CV_32F);
  for (std::size_t i = 0; i < labels.size(); ++i) responses.at<float>(static_cast<int>(i)) = labels[i];
  net->train(cv::ml::TrainData::create(features, cv::ml::ROW_SAMPLE, responses));
  return net;
}

cv::Ptr<cv::ml::ANN_MLP> load_shape_network(const std::filesystem::path& file, int side) {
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
  if (inputs != side * side || outputs != 1)
    throw ShapeNetworkError("the network in '" + file.string() + "' has " + std::to_string(inputs) + " inputs and " +
                            std::to_string(outputs) + " outputs, but patches of side " + std::to_string(side) + " need " +
                            std::to_string(side * side) + " inputs and 1 output: set `side` to the one it was trained with, or retrain it");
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
