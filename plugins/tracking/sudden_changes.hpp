// A change of the room, told from a mover by how it appears. Furniture moved while no one watched,
// or a lamp switched on, turns a large region foreground in a single frame, away from where anything
// was foreground the frame before; a person cannot, since they move a few pixels a frame (a region
// merged with a mover counts by its part away from the mover). Background subtraction (MOG2) keeps
// such a region foreground until it has learnt it (about 2 s at a history of 300 frames), and a
// particle filter scoring the foreground goes to it. So the region's picture is kept aside when it
// appears: until the background model has learnt it, its pixels count as foreground only where the
// frame differs from that picture (a person walking over it), and each pixel leaves as soon as the
// model no longer calls it foreground.
//
// A change over a large part of the frame is a light switch, and is left alone: the person stands
// in it, and their surroundings of the frame before, foreground in the flood but never fresh, would
// stay behind as a ghost of their size when they walk on (train/012 of the KSERA data set).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

namespace percept::tracking {

struct SuddenChangeOptions {
  double min_area = 2500;      // px: the smallest part turned foreground at once that is a change of the room
  int reach = 6;               // px: how far a mover gets from last frame's foreground in one frame
  double difference = 25;      // grey levels (any channel) from the kept picture that count as foreground
  std::int64_t max_age = 300;  // frames a pixel may stay kept aside, at most
  double max_fraction = 0.1;   // a larger change (share of the frame's pixels) is a light switch, left alone
};

class SuddenChanges {
 public:
  explicit SuddenChanges(SuddenChangeOptions options) : options_(options) {}

  // `frame` (8-bit, 3 channels) and `raw`, the background model's foreground for it (8 bits,
  // 255 = foreground, the same size), to the foreground without the room's sudden changes. Sizes
  // are in the frame's pixels.
  cv::Mat filter(const cv::Mat& frame, const cv::Mat& raw);

  // The pixels currently kept aside (255), for tests and overlays.
  const cv::Mat& kept() const { return kept_; }

 private:
  SuddenChangeOptions options_;
  cv::Mat previous_raw_, kept_, picture_, age_;
};

}  // namespace percept::tracking
