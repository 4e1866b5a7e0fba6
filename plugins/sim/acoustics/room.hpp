// Shoebox rooms: geometry and wall reflection coefficients, from absorption or from a target T60.
//
// Room frame: one corner at the origin, the room spans [0, Lx] × [0, Ly] × [0, Lz] metres, z up. The
// six walls are indexed as in Wall. Reflection coefficients are pressure coefficients β = √(1 − α)
// for energy absorption α (Allen & Berkley 1979), frequency independent.
#pragma once

#include <array>
#include <string>

namespace percept::acoustics {

inline constexpr double kSpeedOfSound = 343.0;  // m/s at 20 °C, as the audio algorithms assume

struct Vec3 {
  double x = 0, y = 0, z = 0;
  friend bool operator==(const Vec3&, const Vec3&) = default;
};
double distance(const Vec3& a, const Vec3& b);

enum Wall { kWallX0 = 0, kWallX1, kWallY0, kWallY1, kFloor, kCeiling };

// How a T60 relates to the walls' absorption.
//   kSabine, kEyring: the diffuse-field formulas. The image-source method does not produce a diffuse
//     field: images along the room's short axes meet more walls per metre than those along its long
//     axes, and the slowly decaying directions dominate later on. With uniform absorption its RIRs
//     decay ~18% slower than Eyring predicts (6×5×3 m), and slower than Sabine except at short T60s.
//   kImageLattice: the decay of the image lattice itself, so that Schroeder integration of this
//     library's RIRs measures the T60 asked for. An image at distance d = c·t in direction u has met
//     about d·|u_a|/L_a walls across axis a, alternately each of its two, so its energy is
//     exp(−d·M(u)) / (4πd)² with M(u) = Σ_a |u_a|·μ_a, μ_a = −ln(β_a,low·β_a,high) / L_a. Images fill
//     space at one per room volume, so the energy arriving at t is ∝ ∮ exp(−c·t·M(u)) dΩ and the
//     decay curve EDC(t) ∝ ∮ exp(−c·t·M(u)) / M(u) dΩ. Its T20 (−5 to −25 dB, extrapolated to 60) is
//     this formula's T60; Eyring's is the same with M(u) replaced by its mean over directions.
enum class T60Formula { kSabine, kEyring, kImageLattice };

struct ShoeboxRoom {
  Vec3 size;                           // Lx, Ly, Lz in metres
  std::array<double, 6> reflection{};  // β per Wall, in [0, 1]

  // Throws std::invalid_argument for non-positive sizes or absorptions outside [0, 1].
  static ShoeboxRoom from_absorption(const Vec3& size, const std::array<double, 6>& absorption);
  static ShoeboxRoom from_absorption(const Vec3& size, double absorption);
  // Uniform absorption that makes `formula` predict `t60` seconds (0: anechoic); kImageLattice is the
  // one whose RIRs measure t60 (T20, within a few per cent). Sabine cannot reach short T60s in large
  // rooms (it would need α > 1): that throws, naming the shortest reachable T60.
  static ShoeboxRoom from_t60(const Vec3& size, double t60, T60Formula formula, double speed_of_sound = kSpeedOfSound);

  double volume() const { return size.x * size.y * size.z; }
  double surface() const { return 2 * (size.x * size.y + size.x * size.z + size.y * size.z); }
  double wall_area(Wall w) const;
  double absorption(Wall w) const { return 1.0 - reflection[w] * reflection[w]; }
  double diagonal() const;
  // The T60 that `formula` predicts for these walls: Sabine 24·ln10·V / (c·Σ Sᵢαᵢ), Eyring
  // 24·ln10·V / (−c·S·ln(1 − ᾱ)) with the area-weighted mean ᾱ, kImageLattice as described above.
  // 0 when anechoic; infinite when some direction never decays (no absorption at all, or only one
  // axis's walls absorbing under kImageLattice).
  double predicted_t60(T60Formula formula, double speed_of_sound = kSpeedOfSound) const;
  // Whether p is inside the room or on a wall.
  bool contains(const Vec3& p) const;
  // Throws std::invalid_argument naming `what` when p is outside the room.
  void require_inside(const Vec3& p, const std::string& what) const;
};

}  // namespace percept::acoustics
