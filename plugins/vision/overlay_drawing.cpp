#include "overlay_drawing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace percept::vision {
namespace {

const cv::Scalar kRed(0, 0, 255), kBlue(255, 0, 0), kGreen(0, 200, 0), kYellow(0, 220, 255), kWhite(255, 255, 255), kGrey(110, 110, 110),
    kCyan(255, 220, 0), kMagenta(255, 0, 255);

cv::Point at(double x, double y) { return {static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y))}; }

void draw_particles(cv::Mat& img, const ParticleSet& set, const cv::Scalar& colour, bool headings) {
  constexpr double kHeadingPx = 6;
  for (const Particle& p : set.particles) {
    const cv::Point c = at(p.x, p.y);
    if (headings) cv::line(img, c, at(p.x + kHeadingPx * std::cos(p.heading), p.y - kHeadingPx * std::sin(p.heading)), colour, 1);
    cv::circle(img, c, 1, colour, cv::FILLED);
  }
}

void draw_tracks(cv::Mat& img, const Tracks& tracks, const cv::Scalar& colour, int thickness, bool labelled) {
  for (const Track& t : tracks.items) {
    cv::rectangle(img, at(t.box.x, t.box.y), at(t.box.x + t.box.width, t.box.y + t.box.height), colour, thickness, cv::LINE_AA);
    if (labelled)
      cv::putText(img, fmt::format("{} ({:.2f})", t.id, t.confidence), at(t.box.x, t.box.y - 3), cv::FONT_HERSHEY_PLAIN, 0.9, colour, 1,
                  cv::LINE_AA);
  }
}

void draw_strip(cv::Mat& img, const AngleHistogram& h, cv::Rect area, const cv::Scalar& colour, const char* label) {
  cv::Mat roi = img(area);
  roi *= 0.35;  // darken behind the bars
  const double lo = h.edges_deg.front(), hi = h.edges_deg.back();
  double peak = 0;
  for (double p : h.probability) peak = std::max(peak, p);
  for (int b = 0; b < h.bins(); ++b) {
    // The highest angle at the left edge, as the camera image shows it.
    const int x0 = area.x + static_cast<int>((hi - h.edges_deg[static_cast<std::size_t>(b) + 1]) / (hi - lo) * area.width);
    const int x1 = area.x + static_cast<int>((hi - h.edges_deg[static_cast<std::size_t>(b)]) / (hi - lo) * area.width);
    const bool seen = b < static_cast<int>(h.observed.size()) && h.observed[static_cast<std::size_t>(b)];
    if (!seen) {
      cv::line(img, {x0, area.y + area.height - 1}, {x1 - 1, area.y + area.height - 1}, kGrey, 1);
      continue;
    }
    const double p = h.has_evidence && peak > 0 ? h.probability[static_cast<std::size_t>(b)] / peak : 0.0;
    const int bar = static_cast<int>(p * (area.height - 4));
    if (bar > 0) cv::rectangle(img, cv::Rect(x0 + 1, area.y + area.height - bar, std::max(1, x1 - x0 - 2), bar), colour, cv::FILLED);
    cv::line(img, {x0, area.y + area.height - 1}, {x1 - 1, area.y + area.height - 1}, colour, 1);
  }
  const std::string text = h.has_evidence ? label : fmt::format("{} (no evidence)", label);
  cv::putText(img, text, {area.x + 4, area.y + 12}, cv::FONT_HERSHEY_PLAIN, 0.9, kWhite, 1, cv::LINE_AA);
}

}  // namespace

void draw_overlay(cv::Mat& img, const CameraModel& camera, const OverlayContent& c) {
  const double sx = static_cast<double>(img.cols) / camera.width(), sy = static_cast<double>(img.rows) / camera.height();
  const int radius = std::max(4, img.rows / 16);
  if (c.particles) draw_particles(img, *c.particles, kYellow, false);
  if (c.robot_particles) draw_particles(img, *c.robot_particles, kCyan, true);
  if (c.truth) draw_tracks(img, *c.truth, kGreen, 1, false);
  if (c.tracks) draw_tracks(img, *c.tracks, kRed, 2, true);
  if (c.robot_tracks) draw_tracks(img, *c.robot_tracks, kMagenta, 2, true);
  if (c.faces)
    for (const Detection& d : c.faces->items)
      cv::circle(img, {static_cast<int>(d.box.x + d.box.width / 2), static_cast<int>(d.box.y + d.box.height / 2)},
                 static_cast<int>(std::max(d.box.width, d.box.height) / 2), kBlue, 2, cv::LINE_AA);
  if (c.estimate) {
    const ViewDirection dir{c.estimate->azimuth_head_deg, c.estimate->elevation_head_deg.value_or(0.0)};
    const auto px = camera.pixel_of(dir);
    const bool inside = px && camera.contains(*px);
    const double u = px ? std::clamp(px->u, 0.0, camera.width() - 1.0) : (dir.azimuth_deg > 90 ? 0.0 : camera.width() - 1.0);
    const double v = px ? std::clamp(px->v, 0.0, camera.height() - 1.0) : camera.cy();
    const cv::Point at(static_cast<int>(u * sx), static_cast<int>(v * sy));
    cv::circle(img, at, inside ? radius : radius / 2, kRed, inside ? 3 : cv::FILLED, cv::LINE_AA);
    cv::putText(img, fmt::format("{:.0f} deg", dir.azimuth_deg), at + cv::Point(radius + 2, 0), cv::FONT_HERSHEY_PLAIN, 1.0, kRed, 1,
                cv::LINE_AA);
  }
  const int strip = std::max(12, img.rows / 12);
  int y = img.rows;
  for (const auto& [h, colour, label] : {std::tuple{c.fused, kRed, "fused"}, {c.visual, kYellow, "visual"}, {c.audio, kGreen, "audio"}}) {
    if (h == nullptr || h->bins() == 0) continue;
    y -= strip;
    if (y < 0) break;
    draw_strip(img, *h, cv::Rect(0, y, img.cols, strip), colour, label);
  }
  cv::putText(img, fmt::format("t = {:.3f} s", ns_to_seconds(c.t)), {6, 18}, cv::FONT_HERSHEY_PLAIN, 1.2, kWhite, 2, cv::LINE_AA);
}

}  // namespace percept::vision
