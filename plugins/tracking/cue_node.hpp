// What the KSERA cue nodes (color_memory, shape_memory, motion_cue, shape_nn) share as nodes: the
// detection-level parameters, the filter's previous estimate they learn at, and checked access to
// the frame and to a particle's patch. The cue convention (README.md): a cue emits the predicted
// ParticleSet unchanged but for each particle's weight, which is the cue's value at that particle.
#pragma once

#include <fmt/format.h>

#include <opencv2/core.hpp>
#include <optional>

#include "cue_common.hpp"
#include "percept/camera/camera_model.hpp"
#include "percept/messages/image.hpp"
#include "percept/messages/pose.hpp"
#include "percept/messages/tracks.hpp"
#include "percept/node.hpp"

namespace percept::tracking {

// The ports of every cue: the frame and the particles in, the scored particles out. Memory cues also
// read the filter's previous estimate, where they learn.
struct CuePorts {
  static constexpr Input<Image> kImage{"image", "the frame (BGR, 8 bits)"};
  static constexpr Input<ParticleSet> kParticles{"particles", "pf_predict's particles to score"};
  static constexpr Output<ParticleSet> kScores{"scores", "the particles in the same order, weight = this cue's value in [0, cap]"};
};
struct MemoryCuePorts : CuePorts {
  static constexpr Input<Tracks> kEstimate{"estimate", "the filter's previous estimate (pf_update.tracks, back-edge): where to learn"};
};

// The cue's value rises by `rise` per detecting frame up to `cap` (B2), and falls by `fall` otherwise.
inline NodeContract with_detection_level(NodeContract c, double detect_threshold) {
  c.param(ParamSpec::real("rise", "detection level gained per frame the cue detects").defaults_to(0.25).range(0, 1))
      .param(ParamSpec::real("fall", "detection level lost per frame it does not").defaults_to(0.1).range(0, 1))
      .param(ParamSpec::real("cap", "the most the detection level (and the cue's value) reaches").defaults_to(1.0).greater_than(0))
      .param(ParamSpec::real("detect_threshold", "best similarity over the particles that counts as detecting")
                 .defaults_to(detect_threshold)
                 .range(0, 1));
  return c;
}

inline DetectionLevel detection_level(const Context& ctx) {
  return DetectionLevel(ctx.param<double>("rise"), ctx.param<double>("fall"), ctx.param<double>("cap"),
                        ctx.param<double>("detect_threshold"));
}

// Learning happens at the filter's own estimate, and only when the filter is sure of it, so that a
// memory never learns the floor while the particles are still spread out.
inline NodeContract with_learning(NodeContract c) {
  c.param(ParamSpec::integer("target_id", "the track id of the estimate to learn at").defaults_to(1).at_least(1))
      .param(ParamSpec::real("learn_confidence", "learn only at an estimate at least this confident").defaults_to(0.7).range(0, 1));
  return c;
}

// The estimate's centre when it is the target's, confident, and stamped `frame_time` (the frame the
// caller kept from its previous call): a memory learns from the frame the estimate was made on, not
// from the current one, where the target has already moved on (learning there drags the memory, and
// with it the filter, behind a walking person).
inline std::optional<cv::Point2d> confident_estimate(const Context& ctx, const Input<Tracks>& port, std::optional<Timestamp> frame_time) {
  const Tracks* tracks = ctx.get(port);
  if (!tracks || !frame_time || ctx.input(port).timestamp() != *frame_time) return std::nullopt;
  for (const Track& t : tracks->items)
    if (t.id == ctx.param<std::int64_t>("target_id") && t.confidence >= ctx.param<double>("learn_confidence"))
      return cv::Point2d(t.box.x + t.box.width / 2, t.box.y + t.box.height / 2);
  return std::nullopt;
}

// The frame's pixels (a read-only header) as an 8-bit BGR image, or a failure naming what came.
inline const cv::Mat& bgr_of(const Context& ctx, const Input<Image>& port) {
  const Image& image = ctx.require(port);
  if (image.pixels.type() != CV_8UC3)
    ctx.fail(fmt::format("input '{}' must carry 8-bit BGR images, got {} channel(s) of type {}", port.name, image.pixels.channels(),
                         image.pixels.type()));
  return image.pixels.view();
}

// The shape network's `camera` parameter: a ceiling calibration, whose lens's nadir patches are
// turned about; empty: the image centre (what nadir_or_centre then gives).
inline ParamSpec nadir_camera_param() {
  return ParamSpec::existing_file("camera", "ceiling camera calibration, for the nadir patches are turned about; empty: the image centre")
      .defaults_to("");
}
// The ceiling calibration that parameter `camera` names, or a failure saying it is not one. The node
// maps pixels onto the planes at the heights its `plane_params` give, which must lie below the lens.
inline CameraModel ceiling_camera_of(const Context& ctx, std::initializer_list<std::string_view> plane_params = {}) {
  const std::string file = ctx.param<std::string>("camera");
  CameraModel model = CameraModel::load(file);
  if (model.mounting() != CameraMounting::kCeiling)
    ctx.fail(fmt::format("parameter 'camera': '{}' is not a ceiling camera (mounting: ceiling with a height)", file));
  for (const std::string_view plane_param : plane_params) {
    const double plane = ctx.param<double>(plane_param);
    if (model.mounting_height_m() <= plane)
      ctx.fail(
          fmt::format("parameter 'camera': '{}' hangs {} m above the floor, not above parameter '{}' ({} m): pixels are mapped onto "
                      "that plane, which must lie below the lens",
                      file, model.mounting_height_m(), plane_param, plane));
  }
  return model;
}
inline std::optional<cv::Point2d> nadir_of_camera(const Context& ctx) {
  if (ctx.param<std::string>("camera").empty()) return std::nullopt;
  const CameraModel model = ceiling_camera_of(ctx);
  const PixelPoint nadir = model.pixel_of_floor(model.below_lens(), 0.0);
  return cv::Point2d(nadir.u, nadir.v);
}
inline cv::Point2d nadir_or_centre(const std::optional<cv::Point2d>& nadir, const cv::Mat& frame) {
  return nadir.value_or(cv::Point2d((frame.cols - 1) / 2.0, (frame.rows - 1) / 2.0));
}

// patch_at, failing with the node's parameter named when the image is smaller than the patch.
inline void check_patch_fits(const Context& ctx, int patch, cv::Size image) {
  if (image.width < patch || image.height < patch)
    ctx.fail(fmt::format("the image is {}x{}, smaller than parameter 'patch' = {} px: set 'patch' to at most {}", image.width, image.height,
                         patch, std::min(image.width, image.height)));
}
inline cv::Rect checked_patch(const Context& ctx, cv::Point2d at, int patch, cv::Size image) {
  check_patch_fits(ctx, patch, image);
  return patch_at(at.x, at.y, patch, image);
}

}  // namespace percept::tracking
