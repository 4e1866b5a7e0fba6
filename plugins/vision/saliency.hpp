// Saliency and proto-objects (algorithms.md §A4; seed 000 §4.2). A frame is reduced to `work_width`
// columns; four feature maps, each 0–255, are combined with their weights into one saliency map:
//   skin       the skin-colour likelihood (skin_model.hpp), the feature with the highest weight;
//   colour     centre-surround contrast of the chroma (|Cr − Cr̄| + |Cb − Cb̄|, surround a box of
//              `surround` of the width), ×`contrast_gain`;
//   intensity  centre-surround contrast of the luma, ×`contrast_gain`;
//   motion     |Y(t) − Y(t−1)|, ×`contrast_gain` (0 on the first frame and after a size change).
// Proto-objects are 8-connected regions of two kinds, labelled apart so that a face never leaks into
// the textured background around it: skin regions (likelihood ≥ 128) and the regions of the rest where
// the map reaches `segment_level`. A region needs `min_area` full-resolution pixels and at most
// `max_area_fraction` of the frame; it carries its bounding box and centroid in full-resolution pixels
// and its saliency: the mean of the map over the region (0–255), scaled by max_aspect / aspect when its
// box is more elongated than `max_aspect` (proto-objects are compact: a door frame, an arm or a pole
// is not a head), and by max_width_ratio / (width / height) when it is wider than `max_width_ratio`
// (people stand upright: a face is taller than wide, and more so with the neck its skin region joins,
// while a band of facade, a row of fruit or a shelf lies across the image).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "skin_model.hpp"

namespace percept::vision {

struct SaliencyWeights {
  double skin = 3.0, colour = 1.0, intensity = 1.0, motion = 1.0;
};

struct SaliencyParams {
  int work_width = 160;
  SaliencyWeights weights;
  double segment_level = 32;       // 0–255
  double min_area = 400;           // full-resolution pixels
  double max_area_fraction = 0.3;  // larger regions are background, not objects
  double surround = 0.125;         // of the working width
  double contrast_gain = 4.0;      // a contrast of 64 grey levels saturates the feature
  int centre = 5;                  // centre box of the contrasts, working pixels
  double max_aspect = 2.0;         // longer / shorter side of a box above which saliency is scaled down
  double max_width_ratio = 1.1;    // width / height of a box above which saliency is scaled down
  SkinModelParams skin;
};

struct ProtoObject {
  cv::Rect2d box;        // full-resolution pixels
  cv::Point2d centroid;  // full-resolution pixels
  double saliency = 0;   // mean of the map over the region, 0–255
  double area = 0;       // full-resolution pixels
};

class ProtoObjectSegmenter {
 public:
  explicit ProtoObjectSegmenter(const SaliencyParams& params = {});

  // Segments one BGR frame (CV_8UC3); keeps the frame's luma for the motion feature of the next one.
  std::vector<ProtoObject> segment(cv::InputArray bgr);
  // The working-resolution saliency map (CV_8U) and feature maps of the last segment() call.
  const cv::Mat& saliency_map() const { return saliency_; }
  const cv::Mat& skin_map() const { return skin_; }
  double scale() const { return scale_; }  // full-resolution pixels per working pixel

 private:
  SaliencyParams params_;
  SkinModel skin_model_;
  cv::Mat previous_luma_, saliency_, skin_;
  double scale_ = 1.0;
};

}  // namespace percept::vision
