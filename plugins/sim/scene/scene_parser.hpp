// Reads a scene file (docs/scenes.md) with the pipelines' treatment of errors: every problem at once,
// each at its file:line:column with a fix (unknown and duplicate keys, values of the wrong kind,
// positions outside the room, a target speaker who talks within the first second, ...).
#pragma once

#include <filesystem>
#include <stdexcept>

#include "percept/runtime/diagnostics.hpp"
#include "scene/scene.hpp"

namespace percept::scene {

// Thrown when a scene cannot be simulated; what() is the formatted list of problems.
class InvalidScene : public std::runtime_error {
 public:
  explicit InvalidScene(Diagnostics d) : std::runtime_error(d.format()), diagnostics_(std::move(d)) {}
  const Diagnostics& diagnostics() const { return diagnostics_; }

 private:
  Diagnostics diagnostics_;
};

// Reads `path`, adding every problem to `diag`; the scene is usable only when `diag` stays empty.
Scene read_scene(const std::filesystem::path& path, Diagnostics& diag);
// The same, throwing InvalidScene.
Scene read_scene(const std::filesystem::path& path);

// A target speaker must stay silent for this long at the start of every recording (conventions.md:
// the energy gate calibrates its noise floor on it).
inline constexpr double kLeadingSilence = 1.0;

}  // namespace percept::scene
