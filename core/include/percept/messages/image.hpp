// A camera image. cv::Mat's constness is shallow (a copied header writes into the shared pixels),
// so the pixels are held privately and handed out read-only: as a cv::_InputArray for OpenCV calls
// and through const accessors. A node that draws on a frame calls clone() and owns the copy.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "percept/message_type.hpp"
#include "percept/time.hpp"

namespace percept {

class ReadOnlyMat {
 public:
  ReadOnlyMat() = default;
  // Takes the pixels; the caller must not keep writing into `pixels` afterwards, so it is moved in.
  explicit ReadOnlyMat(cv::Mat&& pixels) : mat_(std::move(pixels)) {}

  int rows() const { return mat_.rows; }
  int cols() const { return mat_.cols; }
  int type() const { return mat_.type(); }
  int channels() const { return mat_.channels(); }
  bool empty() const { return mat_.empty(); }
  cv::Size size() const { return mat_.size(); }
  template <class T>
  const T& at(int row, int col) const {
    return mat_.at<T>(row, col);
  }
  template <class T = uchar>
  const T* ptr(int row) const {
    return mat_.ptr<T>(row);
  }
  // Read-only view for OpenCV functions taking InputArray.
  cv::_InputArray input() const { return cv::_InputArray(mat_); }
  // The pixels as a const header, for code that reads a const cv::Mat&. Keep it const: a cv::Mat
  // copied from it would write into the shared pixels.
  const cv::Mat& view() const { return mat_; }
  // A deep, writable copy.
  cv::Mat clone() const { return mat_.clone(); }

 private:
  cv::Mat mat_;
};

struct Image {
  ReadOnlyMat pixels;
  Timestamp capture_time = 0;
  std::string camera_id;

  void describe(FieldWriter& w) const {
    w.begin_record();
    w.field("width", pixels.cols());
    w.field("height", pixels.rows());
    w.field("channels", pixels.channels());
    w.field("camera_id", camera_id);
  }
};

}  // namespace percept

PERCEPT_MESSAGE_TYPE(percept::Image, "Image", "a camera image (read-only pixels), capture time and camera id");
