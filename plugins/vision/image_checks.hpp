// Checks of the images a vision node receives: clear errors naming the node's input, never a crash
// inside OpenCV.
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "percept/camera/camera_model.hpp"
#include "percept/node.hpp"

namespace percept::vision {

// Fails unless `image` is a non-empty 8-bit image with 1 or 3 channels (3 when `need_colour`).
inline void check_image(Context& ctx, const Image& image, std::string_view port, bool need_colour) {
  const ReadOnlyMat& m = image.pixels;
  if (m.empty() || m.rows() == 0 || m.cols() == 0)
    ctx.fail(fmt::format("input '{}' at t = {} s is an empty image ({}×{})", port, format_seconds(ctx.timestamp()), m.cols(), m.rows()));
  if (m.type() != CV_8UC3 && m.type() != CV_8UC1)
    ctx.fail(fmt::format("input '{}' at t = {} s has {} channels of depth {}; 8-bit grey or BGR images are supported", port,
                         format_seconds(ctx.timestamp()), m.channels(), m.type() & CV_MAT_DEPTH_MASK));
  if (need_colour && m.channels() != 3)
    ctx.fail(
        fmt::format("input '{}' at t = {} s is a grey-scale image, and this node needs colour (BGR, 3 channels); "
                    "fix: read the video with video_source color: bgr (a grey video then has no skin colour to find)",
                    port, format_seconds(ctx.timestamp())));
}

// Camera pixels per image pixel for an image of `width` × `height` seen through `camera` (loaded from
// parameter `camera`, file `path`): the same lens at another resolution scales, so the image may be a
// resized one; another aspect ratio means another crop or lens, and fails rather than map to wrong
// angles.
inline double camera_pixels_per_image_pixel(const Context& ctx, std::string_view what, int width, int height, const CameraModel& camera,
                                            std::string_view path) {
  const double sx = static_cast<double>(camera.width()) / width, sy = static_cast<double>(camera.height()) / height;
  if (std::abs(sx - sy) > 0.01 * std::max(sx, sy))
    ctx.fail(
        fmt::format("{} at t = {} s is {}×{}, but param 'camera' ('{}') is calibrated for {}×{}, another aspect ratio, so its angles "
                    "would be wrong; fix: a camera file calibrated for {}×{}, or images of {}×{} (video_source resizes with width: "
                    "and height:; image_sequence_source takes the images as they are, so a folder must hold one size)",
                    what, format_seconds(ctx.timestamp()), width, height, path, camera.width(), camera.height(), width, height,
                    camera.width(), camera.height()));
  return sx;
}

}  // namespace percept::vision
