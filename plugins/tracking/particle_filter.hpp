// The particle filter of KSERA's person and robot localization (seed 001, algorithms.md B1, eqs. 1-3):
// uniform initialization over the image, the two transition models (a Gaussian random walk for the
// person, the robot's commanded motion plus noise), systematic resampling and the weighted-mean
// estimate. Particles are in image pixels (u right, v down) with the heading of conventions.md
// "Ceiling camera": psi = atan2(-dv, du), counter-clockwise as displayed.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <stdexcept>
#include <vector>

#include "percept/camera/camera_model.hpp"
#include "percept/messages/pose.hpp"

namespace percept::tracking {

// A reproducible generator: the same seed gives the same particles on every run.
using ParticleRng = std::mt19937_64;

struct ImageArea {
  int width = 0, height = 0;
};

// `count` particles uniform over the image, weights 1/count; headings uniform in (-pi, pi] when
// `with_heading` (the robot), else 0. Throws std::invalid_argument for count < 1 or an empty area.
ParticleSet uniform_particles(int count, ImageArea area, bool with_heading, ParticleRng& rng);

// Person (eq. 3): every particle moves by N(0, sigma^2) in u and v; positions stay in the image.
void random_walk(ParticleSet& set, double sigma_px, ImageArea area, ParticleRng& rng);

// The robot's commanded velocity over one step of dt seconds.
struct CommandedMotion {
  double speed = 0;      // forward: pixels/s, or m/s on the floor when a camera model is given
  double turn_rate = 0;  // rad/s, positive turns left
  double dt = 0;         // s
};

struct MotionNoise {
  double position_px = 1.0;   // standard deviation per step
  double heading_rad = 0.05;  // standard deviation per step
};

// Where the robot's motion is integrated: on the floor plane `plane_height_m` above the floor through
// the ceiling camera's model (speed in m/s), or directly in pixels (speed in pixels/s, no camera).
struct FloorProjection {
  const CameraModel* camera = nullptr;
  double plane_height_m = 0;
};

// Robot (B1): conventions.md's motion update u += s cos(psi) dt, v -= s sin(psi) dt, psi += w dt for
// every particle with its own heading, then Gaussian noise. Particles whose heading is wrong move the
// wrong way and lose weight, which is how the filter comes to know the robot's orientation.
void commanded_motion(ParticleSet& set, const CommandedMotion& motion, const MotionNoise& noise, const FloorProjection& floor,
                      ImageArea area, ParticleRng& rng);

// Replaces a fraction of the particles by uniform ones (every k-th), so that a filter that lost its
// target can find it again anywhere in the image.
void reseed_uniform(ParticleSet& set, double fraction, ImageArea area, bool with_heading, ParticleRng& rng);

// Replaces a fraction of the particles (every k-th, between reseed_uniform's) by draws around
// `proposals`, each picked with probability proportional to its weight: position N(0, spread_px^2)
// per axis, heading N(0, heading_rad^2) about the proposal's. A detector's proposals bring the
// filter to a target whose likelihood is too narrow for uniform draws to hit (Isard and Blake's
// importance sampling, ICONDENSATION). No proposal with positive weight: nothing changes.
void reseed_around(ParticleSet& set, const ParticleSet& proposals, double fraction, double spread_px, double heading_rad, ImageArea area,
                   ParticleRng& rng);

// Weights normalized to sum 1; all-zero or non-finite weights become uniform (no evidence).
std::vector<double> normalized_weights(const std::vector<double>& raw);

// Systematic resampling (one uniform offset, N evenly spaced pointers into the cumulative weights):
// the lowest-variance of the standard schemes. `weights` must be normalized and as long as the set.
ParticleSet systematic_resample(const ParticleSet& set, const std::vector<double>& weights, ParticleRng& rng);

struct Estimate {
  double x = 0, y = 0, heading = 0;  // weighted mean; heading as the circular mean
  double spread = 0;                 // weighted RMS distance of the particles from (x, y), pixels
  double mass_in_box = 0;            // weight of the particles inside the box centred on (x, y)
};

// The weighted mean (B1: valid while the posterior is unimodal), with its spread and the posterior
// mass inside a box_w x box_h box around it (how sure the filter is that the target is there).
Estimate weighted_mean(const ParticleSet& set, const std::vector<double>& weights, double box_w, double box_h);

// The centre of the silhouette of someone standing at `feet` (the ground truth's box convention):
// half-way in the image between their feet on the floor and their top at `top_height`.
PixelPoint silhouette_centre(const CameraModel& camera, FloorPoint feet, double top_height);

}  // namespace percept::tracking
