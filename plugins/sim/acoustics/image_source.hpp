// Room impulse responses of shoebox rooms by the image-source method (Allen & Berkley, "Image method
// for efficiently simulating small-room acoustics", JASA 65(4), 1979).
//
// Mirroring the source in the walls, again and again, fills space with images; the image with lattice
// index m = (mx, my, mz) and parity q = (qx, qy, qz) ∈ {0, 1}³ sits at, along x,
//   (1 − 2·qx)·xs + 2·mx·Lx
// and its sound has met the wall x = 0 |mx − qx| times and the wall x = Lx |mx| times. It arrives at
// a microphone at distance d after d/c seconds with amplitude Π βʷᵃˡˡ^(reflections) / (4π·d), written
// into the RIR as a band-limited impulse at the exact fractional delay (fractional_delay.hpp). The
// reflection order is the total number of reflections.
//
// Optionally the RIR then goes through Allen & Berkley's high-pass filter (their appendix: zeros at
// DC and at R = e^(−ωc/fs), poles at R·e^(±iωc/fs)), which removes the DC offset that a sum of
// positive impulses has; the paper puts it at 100 Hz.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "acoustics/fractional_delay.hpp"
#include "acoustics/room.hpp"

namespace percept::acoustics {

struct RirConfig {
  int sample_rate = 16000;
  double speed_of_sound = kSpeedOfSound;
  // RIR length in samples; 0: long enough for the room's T60 (kImageLattice) and for the direct path
  // from the farthest corner (default_length()).
  std::size_t length = 0;
  // Images with min_order ≤ reflection order ≤ max_order contribute; max_order < 0: every image that
  // arrives within the length. (min_order lets a renderer split early from late reflections.)
  int min_order = 0;
  int max_order = -1;
  int fractional_delay_taps = 81;
  bool high_pass = true;
  double high_pass_hz = 100.0;
};

class ImageSourceModel {
 public:
  // Throws std::invalid_argument for an invalid configuration.
  ImageSourceModel(const ShoeboxRoom& room, const RirConfig& config);

  const ShoeboxRoom& room() const { return room_; }
  const RirConfig& config() const { return config_; }
  std::size_t length() const { return length_; }
  std::size_t lead() const { return lead_; }
  // max(T60, diagonal / c)·fs plus the lead and the fractional-delay window, T60 by kImageLattice.
  static std::size_t default_length(const ShoeboxRoom& room, const RirConfig& config);

  // The RIR from `source` to `mic` (both inside the room, else std::invalid_argument): length()
  // samples, sample lead() being the emission time. The lead keeps the sinc's precursor of a path
  // shorter than the window (0.86 m at 16 kHz) whole; convolving with the RIR delays by lead() samples
  // more than the acoustics do, so renderers drop the first lead() output samples.
  std::vector<float> rir(const Vec3& source, const Vec3& mic) const;
  // Adds the RIR to `out` (out.size() ≥ length(), else std::invalid_argument; samples beyond length()
  // stay untouched). Returns the number of images that contributed.
  std::size_t add_rir(const Vec3& source, const Vec3& mic, std::span<float> out) const;

  // The distance below which an image still touches the RIR's length() samples.
  double max_distance() const { return max_distance_; }

 private:
  ShoeboxRoom room_;
  RirConfig config_;
  std::size_t length_ = 0;
  std::size_t lead_ = 0;
  double max_distance_ = 0;
  FractionalDelay delay_;
};

// Allen & Berkley's high-pass filter, in place (exposed for tests and for signals built elsewhere).
void allen_berkley_high_pass(std::span<float> signal, double cutoff_hz, int sample_rate);

}  // namespace percept::acoustics
