#include "keypoint_memory.hpp"

#include <algorithm>
#include <cstring>
#include <opencv2/core/hal/hal.hpp>
#include <opencv2/imgproc.hpp>

namespace percept::tracking {

namespace {

cv::Mat integral_of_points(const std::vector<cv::KeyPoint>& points, const std::vector<bool>& keep, cv::Size image) {
  cv::Mat counts = cv::Mat::zeros(image, CV_8U);  // cv::integral takes 8-bit counts (ORB keeps keypoints apart)
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!keep[i]) continue;
    const int c = std::clamp(static_cast<int>(points[i].pt.x), 0, image.width - 1);
    const int r = std::clamp(static_cast<int>(points[i].pt.y), 0, image.height - 1);
    counts.at<uchar>(r, c) = cv::saturate_cast<uchar>(counts.at<uchar>(r, c) + 1);
  }
  cv::Mat integral;
  cv::integral(counts, integral, CV_32S);
  return integral;
}

}  // namespace

FrameKeypoints detect_keypoints(cv::ORB& orb, const cv::Mat& gray) {
  FrameKeypoints f;
  orb.detectAndCompute(gray, cv::noArray(), f.points, f.descriptors);
  return f;
}

int KeypointMemory::nearest(const std::deque<Descriptor>& memory, const uchar* d) {
  int best = 257;
  for (const Descriptor& m : memory) best = std::min(best, cv::hal::normHamming(d, m.data(), static_cast<int>(m.size())));
  return best;
}

void KeypointMemory::remember(std::deque<Descriptor>& memory, const uchar* d) {
  Descriptor copy{};
  std::memcpy(copy.data(), d, copy.size());
  memory.push_back(copy);
  if (static_cast<int>(memory.size()) > capacity_) memory.pop_front();
}

void KeypointMemory::learn(const FrameKeypoints& frame, const cv::Rect& patch) {
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    const bool inside = patch.contains(cv::Point(static_cast<int>(frame.points[i].pt.x), static_cast<int>(frame.points[i].pt.y)));
    remember(inside ? target_ : background_, frame.descriptors.ptr<uchar>(static_cast<int>(i)));
  }
}

void KeypointMemory::match(FrameKeypoints& frame, cv::Size image) const {
  std::vector<bool> matched(frame.points.size(), false), all(frame.points.size(), true);
  for (std::size_t i = 0; i < frame.points.size() && !target_.empty(); ++i) {
    const uchar* d = frame.descriptors.ptr<uchar>(static_cast<int>(i));
    const int to_target = nearest(target_, d);
    matched[i] = to_target <= max_distance_ && to_target < ratio_ * nearest(background_, d);
  }
  frame.matched_integral = integral_of_points(frame.points, matched, image);
  frame.keypoint_integral = integral_of_points(frame.points, all, image);
}

}  // namespace percept::tracking
