// Sample-rate conversion by band-limited interpolation (Smith's windowed-sinc method): output sample
// n is Σ_i x[i]·fc·sinc(fc·(n·M/L − i))·w(…) with the rates' ratio L/M in lowest terms, the cutoff fc
// just below the lower of the two Nyquist frequencies (relative to the input's), and a Kaiser window
// (β = 8.6, about 90 dB stop-band attenuation) 32 zero crossings wide on each side. espeak-ng speaks
// at 22 050 Hz; scenes run at 16 kHz.
#pragma once

#include <span>
#include <vector>

namespace percept::scene {

// `x` sampled at `from` Hz, at `to` Hz: ⌈x.size()·to/from⌉ samples. Returns x unchanged when the rates
// agree. Throws std::invalid_argument for non-positive rates.
std::vector<float> resample(std::span<const float> x, int from, int to);

}  // namespace percept::scene
