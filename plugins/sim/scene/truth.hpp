// The ground truth of a simulated recording, from the scene's geometry: at 30 Hz (audio-only
// recordings, conventions.md), the target's mouth seen from the head centre in the head frame
// (azimuth, elevation), the body-frame azimuth (head azimuth + pan; the pan is 0 in part 1),
// whether the target is inside one of their speaking intervals, and in_view unknown (no camera).
#pragma once

#include <vector>

#include "scene/scene.hpp"
#include "scene/simulation.hpp"
#include "scene/truth_csv.hpp"

namespace percept::scene {

inline constexpr int kTruthRate = 30;  // rows per second

// Rows at t = k/30 s (rounded to the nanosecond) for every t < the recording's duration.
std::vector<TruthSample> truth_rows(const Scene& scene, const Simulation& sim);

}  // namespace percept::scene
