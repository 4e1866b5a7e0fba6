// Image positions to an angle histogram through the shared camera model (conventions.md "Frames and
// angles", "Angle histograms"). Every weighted position is kept with the head pan of its frame, so a
// period's histogram can be given in the head frame at the period's end (azimuth + pan(t) − pan(end):
// a target that stays put in the room stays in its bin while the head turns) or in the body frame
// (azimuth + pan(t)). A bin is observed when its centre lies inside the camera's horizontal field of
// view in at least one frame of the period.
#pragma once

#include <vector>

#include "percept/camera/camera_model.hpp"
#include "percept/messages/angle_histogram.hpp"

namespace percept::vision {

class AzimuthHistogramBuilder {
 public:
  AzimuthHistogramBuilder(CameraModel camera, AngleHistogram empty, bool body_frame);

  // One frame was looked at with the head at `pan_deg`.
  void add_view(double pan_deg);
  // A position seen in that frame, with its weight (> 0).
  void add(PixelPoint p, double pan_deg, double weight);
  // The period's histogram expressed at `end_pan_deg`: normalized over the bins when anything was
  // added, else the explicit "no evidence" histogram; then starts the next period.
  AngleHistogram take(double end_pan_deg);

  const CameraModel& camera() const { return camera_; }

 private:
  double to_output(double head_azimuth_deg, double pan_deg, double end_pan_deg) const;

  struct Vote {
    double azimuth_head_deg, pan_deg, weight;
  };
  CameraModel camera_;
  AngleHistogram empty_;
  bool body_frame_;
  std::array<double, 2> fov_deg_{};
  std::vector<double> view_pans_;
  std::vector<Vote> votes_;
};

}  // namespace percept::vision
