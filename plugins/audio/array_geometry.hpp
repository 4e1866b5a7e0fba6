// Microphone array geometry: the positions of the microphones in the head frame (conventions.md:
// x to the robot's right, y ahead, z up; metres), read from a YAML file such as
// config/arrays/robot_head.yaml. Channel c of the audio is microphone c of the file. Shared by
// `srp_phat` and its tests.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace percept::audio {

struct Microphone {
  std::string name;
  std::array<double, 3> position{};  // metres, head frame
};

struct ArrayGeometry {
  std::string name;
  std::vector<Microphone> microphones;

  int size() const { return static_cast<int>(microphones.size()); }
  double distance(int i, int j) const;
  // True when every microphone lies on one line in the horizontal plane: such an array cannot tell a
  // direction from its mirror image about that line (the head's front/back ambiguity).
  bool is_linear() const;
  // True when the array is linear along the head's x axis, so that 0–180° holds every direction
  // it can tell apart.
  bool is_linear_along_x() const;
};

// Reads `path`; throws std::runtime_error naming the file, the line and what is wrong (fewer than two
// microphones, a position that is not 2 or 3 numbers, two microphones at the same place).
ArrayGeometry load_array_geometry(const std::string& path);

}  // namespace percept::audio
