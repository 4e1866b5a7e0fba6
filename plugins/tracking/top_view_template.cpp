#include "top_view_template.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace percept::tracking {
namespace {

// Bilinear read of an 8-bit BGR frame; false outside it.
bool sample(const cv::Mat& frame, double x, double y, cv::Vec3d& out) {
  if (x < 0 || y < 0 || x > frame.cols - 1 || y > frame.rows - 1) return false;
  const int x0 = std::min(static_cast<int>(x), frame.cols - 2), y0 = std::min(static_cast<int>(y), frame.rows - 2);
  const double ax = x - x0, ay = y - y0;
  const cv::Vec3b* r0 = frame.ptr<cv::Vec3b>(y0);
  const cv::Vec3b* r1 = frame.ptr<cv::Vec3b>(y0 + 1);
  for (int c = 0; c < 3; ++c)
    out[c] = (1 - ay) * ((1 - ax) * r0[x0][c] + ax * r0[x0 + 1][c]) + ay * ((1 - ax) * r1[x0][c] + ax * r1[x0 + 1][c]);
  return true;
}

// Opponent channels: lightness, red-green, yellow-blue. Correlated in BGR, a grey pattern of the
// template's light and dark matches it as well as the red marker does, since the marker is dark in
// blue and green and its red equals the top's; here the marker's colour carries its own weight.
cv::Vec3d opponent(const cv::Vec3d& bgr) { return {(bgr[0] + bgr[1] + bgr[2]) / 3.0, bgr[2] - bgr[1], (bgr[2] + bgr[1]) / 2.0 - bgr[0]}; }

}  // namespace

TopViewTemplate::TopViewTemplate(const cv::Mat& image, double width_m, int step) {
  if (image.depth() != CV_8U || (image.channels() != 3 && image.channels() != 4))
    throw std::invalid_argument("the template must be an 8-bit BGR or BGRA image");
  if (!(width_m > 0) || step < 1) throw std::invalid_argument("the template needs a positive width and sampling step");
  const double metres_per_px = width_m / image.cols;
  const double cx = (image.cols - 1) / 2.0, cy = (image.rows - 1) / 2.0;
  for (int r = step / 2; r < image.rows; r += step)
    for (int c = step / 2; c < image.cols; c += step) {
      cv::Vec3d bgr;
      if (image.channels() == 4) {
        const cv::Vec4b& px = image.at<cv::Vec4b>(r, c);
        if (px[3] < 128) continue;
        bgr = {double(px[0]), double(px[1]), double(px[2])};
      } else {
        const cv::Vec3b& px = image.at<cv::Vec3b>(r, c);
        bgr = {double(px[0]), double(px[1]), double(px[2])};
      }
      points_.push_back({(c - cx) * metres_per_px, (cy - r) * metres_per_px, opponent(bgr)});
    }
  if (points_.size() < 3) throw std::invalid_argument("the template has fewer than 3 opaque sample points");
  cv::Vec3d mean(0, 0, 0);
  for (const Point& p : points_) mean += p.colour;
  mean /= static_cast<double>(points_.size());
  double spread = 0;
  for (const Point& p : points_) spread += (p.colour - mean).dot(p.colour - mean);
  if (spread < 1e-9) throw std::invalid_argument("the template is one flat colour: there is nothing to correlate");
}

TopViewTemplate::LocalMap TopViewTemplate::local_map(const CameraModel& camera, double plane_height_m, double u, double v) {
  // The camera's mapping from the top's plane to pixels, linearized at the pose over a few
  // centimetres: across the target it bends by far less than a pixel.
  constexpr double kDelta = 0.05;
  const FloorPoint at = camera.floor_of({u, v}, plane_height_m);
  const PixelPoint o = camera.pixel_of_floor(at, plane_height_m);
  const PixelPoint ex = camera.pixel_of_floor({at.x + kDelta, at.y}, plane_height_m);
  const PixelPoint ey = camera.pixel_of_floor({at.x, at.y + kDelta}, plane_height_m);
  return {o.u, o.v, (ex.u - o.u) / kDelta, (ey.u - o.u) / kDelta, (ex.v - o.v) / kDelta, (ey.v - o.v) / kDelta};
}

double TopViewTemplate::correlate(const cv::Mat& frame, const LocalMap& m, double heading) const {
  const double c = std::cos(heading), s = std::sin(heading);
  double n = 0;
  cv::Vec3d sum_seen(0, 0, 0), sum_template(0, 0, 0), cross(0, 0, 0), sq_seen(0, 0, 0), sq_template(0, 0, 0);
  for (const Point& p : points_) {
    const double dx = p.ahead_m * c - p.left_m * s, dy = p.ahead_m * s + p.left_m * c;
    cv::Vec3d value;
    if (!sample(frame, m.u + m.du_dx * dx + m.du_dy * dy, m.v + m.dv_dx * dx + m.dv_dy * dy, value)) continue;
    const cv::Vec3d a = opponent(value), &b = p.colour;
    n += 1;
    sum_seen += a;
    sum_template += b;
    cross += a.mul(b);
    sq_seen += a.mul(a);
    sq_template += b.mul(b);
  }
  if (2 * n < static_cast<double>(points_.size())) return 0.0;
  double covariance = 0, var_seen = 0, var_template = 0;
  for (int k = 0; k < 3; ++k) {
    covariance += cross[k] - sum_seen[k] * sum_template[k] / n;
    var_seen += sq_seen[k] - sum_seen[k] * sum_seen[k] / n;
    var_template += sq_template[k] - sum_template[k] * sum_template[k] / n;
  }
  // Below a grey level of spread per sample the frame is flat there (or black): no evidence either way.
  if (var_seen < n || var_template <= 0) return 0.0;
  return covariance / std::sqrt(var_seen * var_template);
}

double TopViewTemplate::score(const cv::Mat& frame, const CameraModel& camera, double plane_height_m, double u, double v,
                              double heading) const {
  return correlate(frame, local_map(camera, plane_height_m, u, v), heading);
}

std::vector<Particle> TopViewTemplate::search(const cv::Mat& frame, const CameraModel& camera, const SearchGrid& grid) const {
  std::vector<Particle> found;
  for (int v = grid.step_px / 2; v < frame.rows; v += grid.step_px)
    for (int u = grid.step_px / 2; u < frame.cols; u += grid.step_px) {
      const LocalMap m = local_map(camera, grid.plane_height_m, u, v);
      Particle best{static_cast<double>(u), static_cast<double>(v), 0.0, -1.0};
      for (int k = 0; k < grid.headings; ++k) {
        const double heading = -std::numbers::pi + 2 * std::numbers::pi * k / grid.headings;
        if (const double r = correlate(frame, m, heading); r > best.weight) {
          best.heading = heading;
          best.weight = r;
        }
      }
      if (best.weight >= grid.min_score) found.push_back(best);
    }
  std::sort(found.begin(), found.end(), [](const Particle& a, const Particle& b) { return a.weight > b.weight; });
  std::vector<Particle> kept;
  for (const Particle& p : found) {
    if (static_cast<int>(kept.size()) >= grid.count) break;
    const bool apart =
        std::all_of(kept.begin(), kept.end(), [&](const Particle& q) { return std::hypot(p.x - q.x, p.y - q.y) >= grid.separation_px; });
    if (apart) kept.push_back(p);
  }
  return kept;
}

}  // namespace percept::tracking
