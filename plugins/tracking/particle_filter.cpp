#include "particle_filter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace percept::tracking {

namespace {

void clamp_to(Particle& p, ImageArea area) {
  p.x = std::clamp(p.x, 0.0, static_cast<double>(area.width - 1));
  p.y = std::clamp(p.y, 0.0, static_cast<double>(area.height - 1));
}

double wrap_angle(double a) { return std::remainder(a, 2 * std::numbers::pi); }

Particle uniform_particle(ImageArea area, bool with_heading, ParticleRng& rng) {
  std::uniform_real_distribution<double> u(0.0, area.width - 1.0), v(0.0, area.height - 1.0);
  std::uniform_real_distribution<double> psi(-std::numbers::pi, std::numbers::pi);
  Particle p;
  p.x = u(rng);
  p.y = v(rng);
  p.heading = with_heading ? psi(rng) : 0.0;
  return p;
}

}  // namespace

ParticleSet uniform_particles(int count, ImageArea area, bool with_heading, ParticleRng& rng) {
  if (count < 1) throw std::invalid_argument("a particle filter needs at least 1 particle, got " + std::to_string(count));
  if (area.width < 1 || area.height < 1)
    throw std::invalid_argument("particles need a non-empty image, got " + std::to_string(area.width) + "x" + std::to_string(area.height));
  ParticleSet set;
  set.particles.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    Particle p = uniform_particle(area, with_heading, rng);
    p.weight = 1.0 / count;
    set.particles.push_back(p);
  }
  return set;
}

void random_walk(ParticleSet& set, double sigma_px, ImageArea area, ParticleRng& rng) {
  std::normal_distribution<double> step(0.0, sigma_px);
  for (Particle& p : set.particles) {
    p.x += step(rng);
    p.y += step(rng);
    clamp_to(p, area);
  }
}

void commanded_motion(ParticleSet& set, const CommandedMotion& m, const MotionNoise& noise, const FloorProjection& floor, ImageArea area,
                      ParticleRng& rng) {
  std::normal_distribution<double> position(0.0, noise.position_px), heading(0.0, noise.heading_rad);
  const double distance = m.speed * m.dt;
  for (Particle& p : set.particles) {
    // Forward along the heading at the start of the step, then turn (conventions.md's update).
    const double c = std::cos(p.heading), s = std::sin(p.heading);
    if (floor.camera) {
      // Floor y grows along -v, so a heading counter-clockwise in the image is counter-clockwise on the floor.
      const FloorPoint f = floor.camera->floor_of({p.x, p.y}, floor.plane_height_m);
      const PixelPoint moved = floor.camera->pixel_of_floor({f.x + distance * c, f.y + distance * s}, floor.plane_height_m);
      p.x = moved.u;
      p.y = moved.v;
    } else {
      p.x += distance * c;
      p.y -= distance * s;
    }
    p.heading = wrap_angle(p.heading + m.turn_rate * m.dt + heading(rng));
    p.x += position(rng);
    p.y += position(rng);
    clamp_to(p, area);
  }
}

void reseed_uniform(ParticleSet& set, double fraction, ImageArea area, bool with_heading, ParticleRng& rng) {
  if (fraction <= 0 || set.particles.empty()) return;
  const auto every = static_cast<std::size_t>(std::max(1.0, std::round(1.0 / fraction)));
  for (std::size_t i = every - 1; i < set.particles.size(); i += every) {
    const double w = set.particles[i].weight;
    set.particles[i] = uniform_particle(area, with_heading, rng);
    set.particles[i].weight = w;
  }
}

void reseed_around(ParticleSet& set, const ParticleSet& proposals, double fraction, double spread_px, double heading_rad, ImageArea area,
                   ParticleRng& rng) {
  if (fraction <= 0 || set.particles.empty()) return;
  std::vector<double> weights;
  for (const Particle& q : proposals.particles) weights.push_back(std::isfinite(q.weight) && q.weight > 0 ? q.weight : 0.0);
  if (std::none_of(weights.begin(), weights.end(), [](double w) { return w > 0; })) return;
  std::discrete_distribution<std::size_t> pick(weights.begin(), weights.end());
  std::normal_distribution<double> position(0.0, spread_px), heading(0.0, heading_rad);
  const auto every = static_cast<std::size_t>(std::max(1.0, std::round(1.0 / fraction)));
  for (std::size_t i = every / 2; i < set.particles.size(); i += every) {
    const Particle& q = proposals.particles[pick(rng)];
    Particle& p = set.particles[i];
    p.x = q.x + position(rng);
    p.y = q.y + position(rng);
    p.heading = wrap_angle(q.heading + heading(rng));
    clamp_to(p, area);
  }
}

std::vector<double> normalized_weights(const std::vector<double>& raw) {
  double total = 0;
  for (double w : raw) total += (std::isfinite(w) && w > 0) ? w : 0.0;
  std::vector<double> out(raw.size(), raw.empty() ? 0.0 : 1.0 / static_cast<double>(raw.size()));
  if (!(total > 0) || !std::isfinite(total)) return out;
  for (std::size_t i = 0; i < raw.size(); ++i) out[i] = (std::isfinite(raw[i]) && raw[i] > 0) ? raw[i] / total : 0.0;
  return out;
}

ParticleSet systematic_resample(const ParticleSet& set, const std::vector<double>& weights, ParticleRng& rng) {
  const std::size_t n = set.particles.size();
  if (weights.size() != n)
    throw std::invalid_argument("resampling " + std::to_string(n) + " particles with " + std::to_string(weights.size()) + " weights");
  ParticleSet out;
  out.frame = set.frame;
  out.particles.reserve(n);
  if (n == 0) return out;
  const double step = 1.0 / static_cast<double>(n);
  double pointer = std::uniform_real_distribution<double>(0.0, step)(rng);
  double cumulative = weights[0];
  std::size_t i = 0;
  for (std::size_t k = 0; k < n; ++k) {
    while (pointer > cumulative && i + 1 < n) cumulative += weights[++i];
    Particle p = set.particles[i];
    p.weight = step;
    out.particles.push_back(p);
    pointer += step;
  }
  return out;
}

Estimate weighted_mean(const ParticleSet& set, const std::vector<double>& weights, double box_w, double box_h) {
  Estimate e;
  double sin_sum = 0, cos_sum = 0;
  for (std::size_t i = 0; i < set.particles.size(); ++i) {
    const Particle& p = set.particles[i];
    e.x += weights[i] * p.x;
    e.y += weights[i] * p.y;
    sin_sum += weights[i] * std::sin(p.heading);
    cos_sum += weights[i] * std::cos(p.heading);
  }
  e.heading = std::atan2(sin_sum, cos_sum);
  double squared = 0;
  for (std::size_t i = 0; i < set.particles.size(); ++i) {
    const Particle& p = set.particles[i];
    const double dx = p.x - e.x, dy = p.y - e.y;
    squared += weights[i] * (dx * dx + dy * dy);
    if (std::fabs(dx) <= box_w / 2 && std::fabs(dy) <= box_h / 2) e.mass_in_box += weights[i];
  }
  e.spread = std::sqrt(squared);
  return e;
}

PixelPoint silhouette_centre(const CameraModel& camera, FloorPoint feet, double top_height) {
  const PixelPoint bottom = camera.pixel_of_floor(feet, 0.0), top = camera.pixel_of_floor(feet, top_height);
  return {(bottom.u + top.u) / 2, (bottom.v + top.v) / 2};
}

}  // namespace percept::tracking
