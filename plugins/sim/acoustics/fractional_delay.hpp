// A band-limited impulse at a fractional delay: the Hann-windowed sinc
//
//   h[n] = ½·(1 + cos(2π·(n − τ)/T)) · sin(π·(n − τ)) / (π·(n − τ))   for |n − τ| < T/2, else 0,
//
// with T = `taps`. It is symmetric about τ, so its phase is linear: the delay is τ at every frequency
// below the window's transition band (≈ 2·fs/T wide, just under Nyquist).
//
// An RIR adds ~10⁵ of these, so add() interpolates linearly between tabulated fractional phases (512
// per sample) instead of evaluating three sines and T divisions per impulse: ~8× faster, taps within
// 1e-5 of the exact ones (second-order error (1/512)²/8·max|h''|), delays within 1e-4 sample.
#pragma once

#include <memory>
#include <span>
#include <vector>

namespace percept::acoustics {

class FractionalDelay {
 public:
  // taps ≥ 3; 81 puts the transition band above 0.95·Nyquist.
  explicit FractionalDelay(int taps = 81);

  int taps() const { return taps_; }
  // Half the window span, T/2: a delayed impulse touches samples within this distance of τ.
  double half_width() const { return 0.5 * taps_; }

  // out[n] += gain · h[n] for the taps that fall inside `out`; `delay` is in samples, any value.
  void add(std::span<float> out, double delay, double gain) const;

  // The exact h at offset t = n − τ for a window of `taps`: what the table holds.
  static double exact(double t, int taps);

  static constexpr int kPhases = 512;

 private:
  int taps_;
  int first_;                                        // offset from floor(τ) of a table row's first tap
  int width_;                                        // taps per table row
  std::shared_ptr<const std::vector<float>> table_;  // (kPhases + 1) rows: row p holds h for τ = p / kPhases
};

}  // namespace percept::acoustics
