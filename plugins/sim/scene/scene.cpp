#include "scene/scene.hpp"

namespace percept::scene {

acoustics::ShoeboxRoom RoomSpec::shoebox(double speed_of_sound) const {
  if (t60) return acoustics::ShoeboxRoom::from_t60(size, *t60, formula, speed_of_sound);
  return acoustics::ShoeboxRoom::from_absorption(size, absorption.value_or(std::array<double, 6>{1, 1, 1, 1, 1, 1}));
}

const Person* Scene::target() const {
  for (const auto& p : people)
    if (p.target) return &p;
  return people.empty() ? nullptr : &people.front();
}

std::vector<Vec3> Scene::microphone_positions() const {
  std::vector<Vec3> out;
  for (const auto& p : microphones.positions) out.push_back(head.to_room(p));
  return out;
}

const char* to_string(NoiseKind kind) {
  switch (kind) {
    case NoiseKind::kPoint:
      return "point";
    case NoiseKind::kDiffuse:
      return "diffuse";
    case NoiseKind::kSensor:
      return "sensor";
    case NoiseKind::kBabble:
      return "babble";
  }
  return "?";
}

const char* to_string(SampleFormat format) { return format == SampleFormat::kPcm16 ? "pcm16" : "float32"; }

const char* to_string(acoustics::T60Formula formula) {
  switch (formula) {
    case acoustics::T60Formula::kSabine:
      return "sabine";
    case acoustics::T60Formula::kEyring:
      return "eyring";
    case acoustics::T60Formula::kImageLattice:
      return "image_lattice";
  }
  return "?";
}

const char* to_string(FurnitureShape s) { return s == FurnitureShape::kRound ? "round" : "box"; }

const char* to_string(Posture p) { return p == Posture::kSitting ? "sitting" : "standing"; }

const char* to_string(ClutterShape s) { return s == ClutterShape::kRound ? "round" : "box"; }

const char* to_string(OccluderSide s) {
  switch (s) {
    case OccluderSide::kLeft:
      return "left";
    case OccluderSide::kRight:
      return "right";
    case OccluderSide::kTop:
      return "top";
    case OccluderSide::kBottom:
      return "bottom";
  }
  return "?";
}

}  // namespace percept::scene
