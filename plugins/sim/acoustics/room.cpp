#include "acoustics/room.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace percept::acoustics {
namespace {

// 60 dB of energy decay is a factor 10^6: ln(10^6) = 6·ln10, and the diffuse-field energy balance
// gives T = 4V·6·ln10 / (c·A) = 24·ln10·V / (c·A) for an equivalent absorption area A.
double decay_constant(const ShoeboxRoom& room, double c) { return 24.0 * std::numbers::ln10 * room.volume() / (c * room.surface()); }

// The kImageLattice T20 (room.hpp) for attenuations μ_a per metre: the EDC as a sum over a midpoint grid
// of directions in one octant (M depends on |u_a| only), the −5 and −25 dB times by bisection, and the
// least-squares slope through 64 evenly spaced points between them, as fit_decay() does on an RIR.
double lattice_t20(const std::array<double, 3>& mu, double c) {
  // An axis without absorption keeps the images along it forever (1/d² each, one per 2·L): no decay.
  if (std::min({mu[0], mu[1], mu[2]}) <= 0) return INFINITY;
  constexpr int kGrid = 64;
  std::vector<std::pair<double, double>> dirs;  // (solid-angle weight, M(u))
  for (int i = 0; i < kGrid; ++i) {
    const double theta = (i + 0.5) / kGrid * std::numbers::pi / 2;
    for (int j = 0; j < kGrid; ++j) {
      const double phi = (j + 0.5) / kGrid * std::numbers::pi / 2;
      const double m = mu[0] * std::sin(theta) * std::cos(phi) + mu[1] * std::sin(theta) * std::sin(phi) + mu[2] * std::cos(theta);
      dirs.emplace_back(std::sin(theta), m);
    }
  }
  auto edc = [&](double t) {
    double sum = 0;
    for (const auto& [w, m] : dirs) sum += w * std::exp(-c * t * m) / m;
    return sum;
  };
  const double total = edc(0);
  auto level = [&](double t) { return 10.0 * std::log10(edc(t) / total); };
  auto time_at = [&](double db) {
    double lo = 0, hi = 1.0 / (c * std::max({mu[0], mu[1], mu[2]}));
    while (level(hi) > db) hi *= 2;
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (lo + hi);
      (level(mid) > db ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  const double t5 = time_at(-5), t25 = time_at(-25);
  constexpr int kPoints = 64;
  double mean_t = 0, mean_e = 0, stt = 0, ste = 0;
  std::array<double, kPoints> ts, es;
  for (int k = 0; k < kPoints; ++k) {
    ts[static_cast<std::size_t>(k)] = t5 + (t25 - t5) * k / (kPoints - 1);
    es[static_cast<std::size_t>(k)] = level(ts[static_cast<std::size_t>(k)]);
    mean_t += ts[static_cast<std::size_t>(k)] / kPoints;
    mean_e += es[static_cast<std::size_t>(k)] / kPoints;
  }
  for (int k = 0; k < kPoints; ++k) {
    stt += (ts[static_cast<std::size_t>(k)] - mean_t) * (ts[static_cast<std::size_t>(k)] - mean_t);
    ste += (ts[static_cast<std::size_t>(k)] - mean_t) * (es[static_cast<std::size_t>(k)] - mean_e);
  }
  return -60.0 / (ste / stt);
}

void check_size(const Vec3& size) {
  if (!(size.x > 0 && size.y > 0 && size.z > 0))
    throw std::invalid_argument(fmt::format("room size must be positive, got {} × {} × {} m", size.x, size.y, size.z));
}

}  // namespace

double distance(const Vec3& a, const Vec3& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}

ShoeboxRoom ShoeboxRoom::from_absorption(const Vec3& size, const std::array<double, 6>& absorption) {
  check_size(size);
  ShoeboxRoom room;
  room.size = size;
  for (int w = 0; w < 6; ++w) {
    const double a = absorption[static_cast<std::size_t>(w)];
    if (!(a >= 0 && a <= 1)) throw std::invalid_argument(fmt::format("wall absorption must be in [0, 1], got {} for wall {}", a, w));
    room.reflection[static_cast<std::size_t>(w)] = std::sqrt(1.0 - a);
  }
  return room;
}

ShoeboxRoom ShoeboxRoom::from_absorption(const Vec3& size, double absorption) {
  std::array<double, 6> a;
  a.fill(absorption);
  return from_absorption(size, a);
}

ShoeboxRoom ShoeboxRoom::from_t60(const Vec3& size, double t60, T60Formula formula, double speed_of_sound) {
  check_size(size);
  if (!(t60 >= 0)) throw std::invalid_argument(fmt::format("T60 must be ≥ 0 s, got {}", t60));
  if (t60 == 0) return from_absorption(size, 1.0);
  ShoeboxRoom probe;
  probe.size = size;
  const double k = decay_constant(probe, speed_of_sound);
  double alpha = 0;
  if (formula == T60Formula::kSabine) {
    alpha = k / t60;
    if (alpha > 1)
      throw std::invalid_argument(
          fmt::format("T60 {} s is shorter than Sabine's formula allows in a {} × {} × {} m room (at least {:.3f} s); "
                      "use Eyring or the image lattice",
                      t60, size.x, size.y, size.z, k));
  } else if (formula == T60Formula::kEyring) {
    alpha = 1.0 - std::exp(-k / t60);
  } else {
    // With uniform absorption μ_a = g / L_a, g = −ln(1 − α): the decay curve is a function of g·t, so
    // the T20 is T20(g = 1) / g.
    alpha = 1.0 - std::exp(-lattice_t20({1 / size.x, 1 / size.y, 1 / size.z}, speed_of_sound) / t60);
  }
  return from_absorption(size, alpha);
}

double ShoeboxRoom::wall_area(Wall w) const {
  switch (w) {
    case kWallX0:
    case kWallX1:
      return size.y * size.z;
    case kWallY0:
    case kWallY1:
      return size.x * size.z;
    case kFloor:
    case kCeiling:
      return size.x * size.y;
  }
  return 0;
}

double ShoeboxRoom::diagonal() const { return std::sqrt(size.x * size.x + size.y * size.y + size.z * size.z); }

double ShoeboxRoom::predicted_t60(T60Formula formula, double speed_of_sound) const {
  double area = 0;  // equivalent absorption area Σ Sᵢαᵢ
  for (int w = 0; w < 6; ++w) area += wall_area(static_cast<Wall>(w)) * absorption(static_cast<Wall>(w));
  if (area <= 0) return INFINITY;
  const double mean_alpha = area / surface();
  if (mean_alpha >= 1) return 0;
  const double k = decay_constant(*this, speed_of_sound);
  if (formula == T60Formula::kSabine) return k / mean_alpha;
  if (formula == T60Formula::kEyring) return k / -std::log1p(-mean_alpha);
  const double lengths[3] = {size.x, size.y, size.z};
  std::array<double, 3> mu;
  for (int a = 0; a < 3; ++a) {
    const double b = reflection[static_cast<std::size_t>(2 * a)] * reflection[static_cast<std::size_t>(2 * a + 1)];
    if (b <= 0) return 0;  // every path that crosses this axis dies at its first wall
    mu[static_cast<std::size_t>(a)] = -std::log(b) / lengths[a];
  }
  return lattice_t20(mu, speed_of_sound);
}

bool ShoeboxRoom::contains(const Vec3& p) const {
  return p.x >= 0 && p.x <= size.x && p.y >= 0 && p.y <= size.y && p.z >= 0 && p.z <= size.z;
}

void ShoeboxRoom::require_inside(const Vec3& p, const std::string& what) const {
  if (!contains(p))
    throw std::invalid_argument(
        fmt::format("{} at ({}, {}, {}) m is outside the {} × {} × {} m room", what, p.x, p.y, p.z, size.x, size.y, size.z));
}

}  // namespace percept::acoustics
