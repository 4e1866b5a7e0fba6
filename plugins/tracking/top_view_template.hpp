// A rigid target's known look from straight above (the robot's top: its paint and heading marker),
// scored at a pose through the ceiling camera. The template is an image of the target seen from
// above with its heading along the image's +x axis (left of the target toward -y, up the image) and
// `width_m` metres across; transparent pixels (alpha below 128) are not part of the target. At a
// particle (pixel, floor heading) the template's sample points are laid on the plane of the
// target's top through the camera's local mapping there, so the fish-eye's shrinking and squashing
// toward the image's edge are followed, and the frame is read at them. The score is the normalized
// cross-correlation over three opponent channels (lightness, red-green, yellow-blue), each about its
// own mean: a change of the light's level, which scales or shifts them, leaves it unchanged.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "percept/camera/camera_model.hpp"
#include "percept/messages/pose.hpp"

namespace percept::tracking {

class TopViewTemplate {
 public:
  // `step`: template pixels between sample points. Throws std::invalid_argument when the image has
  // no opaque pixel on the grid, no contrast, or is not 8-bit BGR(A).
  TopViewTemplate(const cv::Mat& bgr_or_bgra, double width_m, int step);

  // The normalized cross-correlation in [-1, 1] of the frame (8-bit BGR) with the template at the
  // pose; 0 when fewer than half of the sample points fall inside the frame or the frame is flat there.
  double score(const cv::Mat& frame, const CameraModel& camera, double plane_height_m, double u, double v, double heading) const;

  // A detector over the whole frame: the best pose at every grid point (`headings` headings), the
  // `count` best of those at least `separation_px` apart and scoring `min_score`, best first
  // (weight = correlation).
  struct SearchGrid {
    double plane_height_m = 0;
    int step_px = 6, headings = 12, count = 5;
    double separation_px = 20, min_score = 0.5;
  };
  std::vector<Particle> search(const cv::Mat& frame, const CameraModel& camera, const SearchGrid& grid) const;

  std::size_t samples() const { return points_.size(); }

 private:
  struct LocalMap {
    double u, v, du_dx, du_dy, dv_dx, dv_dy;  // pixel at the pose and d(pixel)/d(floor metres)
  };
  static LocalMap local_map(const CameraModel& camera, double plane_height_m, double u, double v);
  double correlate(const cv::Mat& frame, const LocalMap& m, double heading) const;

  struct Point {
    double ahead_m, left_m;
    cv::Vec3d colour;  // opponent channels
  };
  std::vector<Point> points_;
};

}  // namespace percept::tracking
