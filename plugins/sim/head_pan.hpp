// The head's pan as a simulated sensor learns it through its `head_pan` back-edge.
#pragma once

#include <fmt/format.h>

#include <cmath>

#include "percept/node.hpp"

namespace percept::sim {

// sim_head publishes the joint's absolute pan, so a connected `head_pan` is absolute. Until its first
// report (the port's initial value) the head is where the scene puts it. A first report far from
// there means the loop started the head elsewhere (sim_head's `initial_pan`), and truth.csv, made
// with the scene's pan, would disagree with the loop's pan: worth a warning, once.
inline double reported_pan(Context& ctx, const Input<HeadCommand>& port, double scene_pan, bool& first_report_seen) {
  if (!ctx.connected(port.name)) return scene_pan;
  const Packet& p = ctx.input(port.name);
  if (p.empty() || p.timestamp() == kTimestampMin) return scene_pan;
  const double pan = p.get<HeadCommand>().pan_deg;
  if (!first_report_seen) {
    first_report_seen = true;
    if (std::fabs(pan - scene_pan) > 1.0)
      ctx.warn(
          fmt::format("the first head pan reported on '{}' is {}°, but the scene starts the head at {}°: start sim_head at the "
                      "scene's pan (`initial_pan: {}`), or the truth and the loop disagree",
                      port.name, pan, scene_pan, scene_pan));
  }
  return pan;
}

}  // namespace percept::sim
