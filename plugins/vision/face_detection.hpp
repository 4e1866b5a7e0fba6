// Viola-Jones face detection with an OpenCV Haar or LBP cascade (the face-detector baseline of the
// speaker localizer): grey, histogram-equalized, detectMultiScale; each face's score is the number of
// neighbouring raw detections that were merged into it.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>
#include <string>
#include <vector>

namespace percept::vision {

struct FaceDetectorParams {
  double scale_factor = 1.1;
  int min_neighbors = 4;
  int min_size = 24;     // pixels, at the detection resolution
  int detect_width = 0;  // reduce wider frames to this width first; 0: full resolution
};

struct Face {
  cv::Rect2d box;  // full-resolution pixels
  int neighbours = 0;
};

class FaceDetection {
 public:
  // Throws std::runtime_error naming the file when it is missing or not a cascade.
  FaceDetection(const std::string& cascade_file, const FaceDetectorParams& params);
  std::vector<Face> detect(cv::InputArray image);

 private:
  cv::CascadeClassifier cascade_;
  FaceDetectorParams params_;
};

}  // namespace percept::vision
