// The shape memory of KSERA's person localization (seed 001, B2 cue 2): keypoint descriptors of the
// target, adapted online; a particle scores the keypoints of its patch that match the target.
//
// The memory is discriminative: it also keeps descriptors seen outside the target's patch, and a
// keypoint matches the target only when it is within `max_distance` of a target descriptor and
// clearly closer to the target than to the background (Lowe's ratio, across the two memories).
// Without that, ORB's edge keypoints, oriented and normalized, look alike on any high-contrast
// outline, and a dark blob would score like the learnt target.
//
// ORB instead of the seed's SURF: SURF is patented and not in Debian's OpenCV (no xfeatures2d). ORB's
// binary descriptors match by Hamming distance (one XOR and popcount per pair), and detecting on a
// whole 640x480 frame takes a few milliseconds on one core, which lets the cue run every frame; SIFT
// would be several times slower for a rotation invariance the top view rarely needs beyond ORB's.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <vector>

namespace percept::tracking {

// The frame's keypoints and, for each, whether its descriptor is in the memory.
struct FrameKeypoints {
  std::vector<cv::KeyPoint> points;
  cv::Mat descriptors;        // one ORB descriptor (32 bytes) per row
  cv::Mat matched_integral;   // integral image (CV_32S) of matched keypoint positions
  cv::Mat keypoint_integral;  // integral image (CV_32S) of all keypoint positions
};

class KeypointMemory {
 public:
  // Keeps up to `capacity` target and as many background descriptors, the oldest replaced first; a
  // frame descriptor matches when its Hamming distance to the nearest target descriptor is at most
  // `max_distance` bits (of 256) and below `ratio` times its distance to the nearest background one.
  KeypointMemory(int capacity, int max_distance, double ratio = 0.8) : capacity_(capacity), max_distance_(max_distance), ratio_(ratio) {}

  bool empty() const { return target_.empty(); }
  int size() const { return static_cast<int>(target_.size()); }

  // Stores the descriptors of the keypoints inside `patch` (the target's patch at its estimate) as
  // the target, and those outside it as the background.
  void learn(const FrameKeypoints& frame, const cv::Rect& patch);
  // Marks which of the frame's keypoints match the memory and fills the integral images.
  void match(FrameKeypoints& frame, cv::Size image) const;

 private:
  using Descriptor = std::array<std::uint8_t, 32>;  // ORB descriptors are 256 bits
  static int nearest(const std::deque<Descriptor>& memory, const uchar* d);
  void remember(std::deque<Descriptor>& memory, const uchar* d);

  int capacity_, max_distance_;
  double ratio_;
  std::deque<Descriptor> target_, background_;
};

// ORB keypoints and descriptors of a grey image.
FrameKeypoints detect_keypoints(cv::ORB& orb, const cv::Mat& gray);

}  // namespace percept::tracking
