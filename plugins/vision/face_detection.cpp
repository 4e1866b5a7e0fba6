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

namespace {

// Always a new matrix (never a view of the frame), which detect_view() may equalize in place.
cv::Mat grey_of(const cv::Mat& image) {
  cv::Mat grey;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else
    image.copyTo(grey);
  return grey;
}

// Left to right, then top to bottom: detectMultiScale collects its candidates from OpenCV's own
// thread pool, so faces come out in arrival order, and sorting keeps every run's output byte-identical.
void sort_faces(std::vector<Face>& faces) {
  std::sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) {
    return std::tie(a.box.x, a.box.y, a.box.width, a.box.height, a.neighbours) <
           std::tie(b.box.x, b.box.y, b.box.width, b.box.height, b.neighbours);
  });
}

// Unites overlapping rectangles until none overlap, so no pixel is searched twice and a face on the
// border of two regions is seen whole.
std::vector<cv::Rect> disjoint_union(std::vector<cv::Rect> rects) {
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < rects.size() && !merged; ++i)
      for (std::size_t j = i + 1; j < rects.size(); ++j)
        if ((rects[i] & rects[j]).area() > 0) {
          rects[i] |= rects[j];
          rects.erase(rects.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;
          break;
        }
  }
  return rects;
}

}  // namespace

cv::Rect search_region(const cv::Rect2d& box, double margin) {
  const double grow = margin * std::max(box.width, box.height);
  return {cv::Point(static_cast<int>(std::floor(box.x - grow)), static_cast<int>(std::floor(box.y - grow))),
          cv::Point(static_cast<int>(std::ceil(box.x + box.width + grow)), static_cast<int>(std::ceil(box.y + box.height + grow)))};
}

void FaceDetection::detect_view(cv::Mat grey, cv::Point origin, std::vector<Face>& faces) {
  double scale = 1.0;
  if (params_.detect_width > 0 && grey.cols > params_.detect_width) {
    scale = static_cast<double>(grey.cols) / params_.detect_width;
    cv::resize(grey, grey, cv::Size(params_.detect_width, static_cast<int>(std::lround(grey.rows / scale))), 0, 0, cv::INTER_AREA);
  }
  if (grey.cols < params_.min_size || grey.rows < params_.min_size) return;
  cv::equalizeHist(grey, grey);
  std::vector<cv::Rect> boxes;
  std::vector<int> neighbours;
  cascade_.detectMultiScale(grey, boxes, neighbours, params_.scale_factor, params_.min_neighbors, 0,
                            cv::Size(params_.min_size, params_.min_size));
  for (std::size_t i = 0; i < boxes.size(); ++i)
    faces.push_back(
        {cv::Rect2d(origin.x + boxes[i].x * scale, origin.y + boxes[i].y * scale, boxes[i].width * scale, boxes[i].height * scale),
         i < neighbours.size() ? neighbours[i] : 0});
}

std::vector<Face> FaceDetection::detect(cv::InputArray image) {
  std::vector<Face> faces;
  detect_view(grey_of(image.getMat()), {0, 0}, faces);
  sort_faces(faces);
  return faces;
}

std::vector<Face> FaceDetection::detect_in(cv::InputArray image, std::vector<cv::Rect> regions) {
  const cv::Mat frame = image.getMat();
  const cv::Rect whole(0, 0, frame.cols, frame.rows);
  for (cv::Rect& r : regions) r &= whole;
  std::erase_if(regions, [](const cv::Rect& r) { return r.area() == 0; });
  std::vector<Face> faces;
  for (const cv::Rect& r : disjoint_union(std::move(regions))) detect_view(grey_of(frame(r)), r.tl(), faces);
  sort_faces(faces);
  return faces;
}

}  // namespace percept::vision
