// The ground truth of a simulated recording, from the scene's geometry: one row per video frame (at
// 30 Hz for audio-only recordings, conventions.md), the target's mouth seen from the head centre in
// the head frame (azimuth, elevation), the body-frame azimuth (head azimuth + the head's pan),
// whether the target is inside one of their speaking intervals, whether the head camera sees the
// target's face centre (head_camera.hpp; unknown without a camera) and the pan.
#pragma once

#include <vector>

#include "scene/scene.hpp"
#include "scene/simulation.hpp"
#include "scene/truth_csv.hpp"

namespace percept::scene {

inline constexpr int kTruthRate = 30;  // rows per second

// Rows at t = k/fps s (rounded to the nanosecond) for every t < the recording's duration.
std::vector<TruthSample> truth_rows(const Scene& scene, const Simulation& sim);

}  // namespace percept::scene
