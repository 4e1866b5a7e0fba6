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

// Unites overlapping rectangles (into their bounding box) until none overlap, so no pixel is searched
// twice and a face across the overlap of two regions is seen whole.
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

cv::Rect search_region(const cv::Rect2d& box, double margin, cv::Size frame) {
  const double grow = margin * std::max(box.width, box.height);
  // Clipped to the frame while still in doubles: a box from any Detections source may be huge or NaN,
  // and only a value within int range may be converted.
  const double x0 = std::clamp(box.x - grow, 0.0, static_cast<double>(frame.width));
  const double y0 = std::clamp(box.y - grow, 0.0, static_cast<double>(frame.height));
  const double x1 = std::clamp(box.x + box.width + grow, 0.0, static_cast<double>(frame.width));
  const double y1 = std::clamp(box.y + box.height + grow, 0.0, static_cast<double>(frame.height));
  if (!(x1 > x0 && y1 > y0)) return {};
  return {cv::Point(static_cast<int>(std::floor(x0)), static_cast<int>(std::floor(y0))),
          cv::Point(static_cast<int>(std::ceil(x1)), static_cast<int>(std::ceil(y1)))};
}

double FaceDetection::detection_scale(int frame_width) const {
  return params_.detect_width > 0 && frame_width > params_.detect_width ? static_cast<double>(frame_width) / params_.detect_width : 1.0;
}

void FaceDetection::detect_view(cv::Mat grey, cv::Point origin, double scale, std::vector<Face>& faces) {
  const cv::Size size = scale > 1.0
                            ? cv::Size(static_cast<int>(std::lround(grey.cols / scale)), static_cast<int>(std::lround(grey.rows / scale)))
                            : grey.size();
  if (size.width < params_.min_size || size.height < params_.min_size) return;  // no face fits (and resize needs a pixel)
  if (size != grey.size()) cv::resize(grey, grey, size, 0, 0, cv::INTER_AREA);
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
  const cv::Mat frame = image.getMat();
  detect_view(grey_of(frame), {0, 0}, detection_scale(frame.cols), faces);
  sort_faces(faces);
  return faces;
}

std::vector<Face> FaceDetection::detect_in(cv::InputArray image, std::vector<cv::Rect> regions) {
  const cv::Mat frame = image.getMat();
  const cv::Rect whole(0, 0, frame.cols, frame.rows);
  for (cv::Rect& r : regions) r &= whole;
  std::erase_if(regions, [](const cv::Rect& r) { return r.area() == 0; });
  std::vector<Face> faces;
  // Every crop is reduced as the whole frame would be, so `min_size` means the same face size in both.
  const double scale = detection_scale(frame.cols);
  for (const cv::Rect& r : disjoint_union(std::move(regions))) detect_view(grey_of(frame(r)), r.tl(), scale, faces);
  sort_faces(faces);
  return faces;
}

}  // namespace percept::vision
