// Planar poses and weighted particle sets, in image pixels (u right, v down) or floor metres; the
// heading follows conventions.md: psi = atan2(−Δv, Δu), counter-clockwise as displayed.
#pragma once

#include <string>
#include <vector>

#include "percept/message_type.hpp"

namespace percept {

struct Pose2D {
  double x = 0, y = 0, heading = 0;  // heading in radians
  std::string frame = "image";       // "image" (pixels) or "floor" (metres)

  void describe(FieldWriter& w) const {
    w.begin_record();
    w.field("x", x);
    w.field("y", y);
    w.field("heading", heading);
    w.field("frame", frame);
  }
};

struct Particle {
  double x = 0, y = 0, heading = 0;
  double weight = 0;
};

struct ParticleSet {
  static constexpr bool kIsList = true;
  std::vector<Particle> particles;
  std::string frame = "image";

  void describe(FieldWriter& w) const {
    for (const auto& p : particles) {
      w.begin_record();
      w.field("x", p.x);
      w.field("y", p.y);
      w.field("heading", p.heading);
      w.field("weight", p.weight);
    }
  }
};

}  // namespace percept

PERCEPT_MESSAGE_TYPE(percept::Pose2D, "Pose2D", "a planar pose (x, y, heading)");
PERCEPT_MESSAGE_TYPE(percept::ParticleSet, "ParticleSet", "weighted particles (x, y, heading, weight)");
