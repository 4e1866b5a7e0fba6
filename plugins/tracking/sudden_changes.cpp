#include "sudden_changes.hpp"

#include <algorithm>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

namespace percept::tracking {

namespace {

// The largest of the three channels' differences, per pixel.
cv::Mat channel_max(const cv::Mat& difference) {
  cv::Mat c[3];
  cv::split(difference, c);
  return cv::max(cv::max(c[0], c[1]), c[2]);
}

// The connected regions of `raw` (8-connected) holding between `min_area` and `max_area` pixels of
// `fresh`, as a mask.
cv::Mat regions_with_fresh(const cv::Mat& raw, const cv::Mat& fresh, double min_area, double max_area) {
  cv::Mat labels;
  const int n = cv::connectedComponents(raw, labels, 8, CV_32S);
  std::vector<int> fresh_pixels(static_cast<std::size_t>(n), 0);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const std::uint8_t* f = fresh.ptr<std::uint8_t>(y);
    for (int x = 0; x < labels.cols; ++x)
      if (f[x]) ++fresh_pixels[static_cast<std::size_t>(l[x])];
  }
  std::vector<std::uint8_t> sudden(static_cast<std::size_t>(n), 0);
  bool any = false;
  for (int i = 1; i < n; ++i)
    if (const int f = fresh_pixels[static_cast<std::size_t>(i)]; f >= min_area && f <= max_area)
      sudden[static_cast<std::size_t>(i)] = 255, any = true;
  cv::Mat out = cv::Mat::zeros(raw.size(), CV_8U);
  if (!any) return out;
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    std::uint8_t* o = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < labels.cols; ++x) o[x] = sudden[static_cast<std::size_t>(l[x])];
  }
  return out;
}

cv::Mat dilated(const cv::Mat& mask, int radius) {
  cv::Mat out;
  cv::dilate(mask, out, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1)));
  return out;
}

}  // namespace

cv::Mat SuddenChanges::filter(const cv::Mat& frame, const cv::Mat& raw) {
  if (frame.type() != CV_8UC3 || raw.type() != CV_8U || frame.size() != raw.size())
    throw std::invalid_argument("SuddenChanges::filter needs an 8-bit colour frame and an 8-bit mask of its size");
  if (kept_.size() != raw.size()) {
    kept_ = cv::Mat::zeros(raw.size(), CV_8U);
    picture_ = cv::Mat::zeros(raw.size(), CV_32FC3);
    age_ = cv::Mat::zeros(raw.size(), CV_16U);
    previous_raw_.release();
  }
  // A pixel the background model has learnt leaves; so does one kept aside too long.
  cv::bitwise_and(kept_, raw, kept_);
  cv::add(age_, cv::Scalar(1), age_, kept_);
  const double max_age = static_cast<double>(std::min<std::int64_t>(options_.max_age, std::numeric_limits<std::uint16_t>::max() - 1));
  kept_.setTo(0, age_ > max_age);
  age_.setTo(0, kept_ == 0);

  cv::Mat out = raw.clone();
  if (cv::countNonZero(kept_) > 0) {
    cv::Mat picture, difference;
    picture_.convertTo(picture, CV_8UC3);
    cv::absdiff(frame, picture, difference);
    const cv::Mat unchanged = (channel_max(difference) <= options_.difference) & kept_;
    out.setTo(0, unchanged);
    // The picture was one noisy frame: it averages over the frames that still show it.
    cv::accumulateWeighted(frame, picture_, 0.2, unchanged);
  }
  if (!previous_raw_.empty()) {
    // A region that turned foreground by a large part at once is a change of the room, and that part
    // is kept aside: a mover standing next to moved furniture stays foreground.
    const cv::Mat fresh = raw & ~dilated(previous_raw_, std::max(1, options_.reach)) & ~kept_;
    const cv::Mat changed =
        regions_with_fresh(raw, fresh, options_.min_area, options_.max_fraction * static_cast<double>(raw.total())) & fresh;
    if (cv::countNonZero(changed) > 0) {
      kept_.setTo(255, changed);
      cv::Mat as_float;
      frame.convertTo(as_float, CV_32FC3);
      as_float.copyTo(picture_, changed);
      out.setTo(0, changed);
    }
  }
  previous_raw_ = raw.clone();
  return out;
}

}  // namespace percept::tracking
