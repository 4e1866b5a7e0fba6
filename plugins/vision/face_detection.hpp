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
  int min_size = 24;     // pixels, at the detection resolution (the frame reduced to detect_width)
  int detect_width = 0;  // reduce wider frames to this width first; 0: full resolution
};

struct Face {
  cv::Rect2d box;  // full-resolution pixels
  int neighbours = 0;
};

// Where to look for a face around a salient region: its box grown on every side by `margin` × its
// longer side (a face's skin region is often its neck's or its shirt's too, with the face at an edge),
// clipped to the frame; empty when nothing of it lies in the frame (or the box is not finite).
cv::Rect search_region(const cv::Rect2d& box, double margin, cv::Size frame);

class FaceDetection {
 public:
  // Throws std::runtime_error naming the file when it is missing or not a cascade.
  FaceDetection(const std::string& cascade_file, const FaceDetectorParams& params);
  // Faces anywhere in the frame.
  std::vector<Face> detect(cv::InputArray image);
  // Faces only inside these regions (full-resolution pixels; overlapping ones are searched once, as
  // their bounding box), each crop reduced as the whole frame would be: attention-gated detection,
  // which costs in proportion to the area searched. No region, no search.
  std::vector<Face> detect_in(cv::InputArray image, std::vector<cv::Rect> regions);

 private:
  // Reduces frames wider than detect_width by this factor (1: full resolution).
  double detection_scale(int frame_width) const;
  // Detections in one grey, full-resolution image of its own (equalized in place), reduced by
  // `scale`, offset by `origin`.
  void detect_view(cv::Mat grey, cv::Point origin, double scale, std::vector<Face>& faces);

  cv::CascadeClassifier cascade_;
  FaceDetectorParams params_;
};

}  // namespace percept::vision
