// The drawing of overlay_writer, apart from its node so that a test can look at one frame: the fused
// estimate as a red circle at its azimuth, faces as blue circles, the audio, visual and fused
// histograms as bar strips along the bottom (180° at the left edge, as the image shows it) and the time.
// For trackers (the KSERA ceiling view, the seed's Figure 2): ground-truth boxes in thin green, tracks
// as boxes labelled with their ids, a target's particles as yellow dots and a second target's (the
// robot's) as cyan dots with a short line along each particle's heading.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "percept/camera/camera_model.hpp"
#include "percept/messages.hpp"

namespace percept::vision {

struct OverlayContent {
  Timestamp t = 0;
  const Detections* faces = nullptr;
  const AngleHistogram* audio = nullptr;
  const AngleHistogram* visual = nullptr;
  const AngleHistogram* fused = nullptr;
  const DirectionEstimate* estimate = nullptr;
  const Tracks* truth = nullptr;
  const Tracks* tracks = nullptr;
  const Tracks* robot_tracks = nullptr;
  const ParticleSet* particles = nullptr;
  const ParticleSet* robot_particles = nullptr;  // drawn with headings
};

// Draws `content` on `bgr` (CV_8UC3, modified in place: pass a copy of a shared frame).
void draw_overlay(cv::Mat& bgr, const CameraModel& camera, const OverlayContent& content);

}  // namespace percept::vision
