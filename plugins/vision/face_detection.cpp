#include "face_detection.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <tuple>

namespace percept::vision {

FaceDetection::FaceDetection(const std::string& cascade_file, const FaceDetectorParams& params) : params_(params) {
  if (!std::filesystem::is_regular_file(cascade_file))
    throw std::runtime_error("the cascade file '" + cascade_file +
                             "' does not exist (Debian's cascades come with opencv-data in /usr/share/opencv4/)");
  bool loaded = false;
  try {
    loaded = cascade_.load(cascade_file);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("'" + cascade_file + "' is not a valid OpenCV cascade: " + e.what());
  }
  if (!loaded || cascade_.empty())
    throw std::runtime_error("'" + cascade_file + "' is not a valid OpenCV cascade (CascadeClassifier::load failed)");
}

std::vector<Face> FaceDetection::detect(cv::InputArray image) {
  cv::Mat grey;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else
    image.copyTo(grey);
  double scale = 1.0;
  if (params_.detect_width > 0 && grey.cols > params_.detect_width) {
    scale = static_cast<double>(grey.cols) / params_.detect_width;
    cv::resize(grey, grey, cv::Size(params_.detect_width, static_cast<int>(std::lround(grey.rows / scale))), 0, 0, cv::INTER_AREA);
  }
  cv::equalizeHist(grey, grey);
  std::vector<cv::Rect> boxes;
  std::vector<int> neighbours;
  cascade_.detectMultiScale(grey, boxes, neighbours, params_.scale_factor, params_.min_neighbors, 0,
                            cv::Size(params_.min_size, params_.min_size));
  std::vector<Face> faces;
  for (std::size_t i = 0; i < boxes.size(); ++i)
    faces.push_back({cv::Rect2d(boxes[i].x * scale, boxes[i].y * scale, boxes[i].width * scale, boxes[i].height * scale),
                     i < neighbours.size() ? neighbours[i] : 0});
  // detectMultiScale collects its candidates from OpenCV's own thread pool, so faces come out in
  // arrival order; left to right (then top to bottom) keeps every run's output byte-identical.
  std::sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) {
    return std::tie(a.box.x, a.box.y, a.box.width, a.box.height, a.neighbours) <
           std::tie(b.box.x, b.box.y, b.box.width, b.box.height, b.neighbours);
  });
  return faces;
}

}  // namespace percept::vision
