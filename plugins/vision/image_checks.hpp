// Checks of the images a vision node receives: clear errors naming the node's input, never a crash
// inside OpenCV.
#pragma once

#include <fmt/format.h>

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

}  // namespace percept::vision
