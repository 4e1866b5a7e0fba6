// FFT convolution: long signals × room impulse responses, whole or streamed block by block.
#pragma once

#include <complex>
#include <cstddef>
#include <span>
#include <vector>

#include "percept/dsp/fft.hpp"

namespace percept::dsp {

// The full linear convolution y[n] = Σ_k a[k]·b[n−k], n = 0 … a.size()+b.size()−2 (empty when either
// input is), by overlap-add with the FFT size that minimizes the work for these lengths.
std::vector<float> fft_convolve(std::span<const float> a, std::span<const float> b, FftBackend backend = FftBackend::kDefault);

// Streams a signal through one fixed kernel, `block` samples in and out per call (overlap-add, no
// latency): output sample n is Σ_k kernel[k]·input[n−k] over all input fed so far. Each call costs two
// FFTs of good_fft_size(block + kernel − 1), so blocks much shorter than the kernel are wasteful.
class OverlapAddConvolver {
 public:
  OverlapAddConvolver(std::span<const float> kernel, std::size_t block, FftBackend backend = FftBackend::kDefault);

  std::size_t block() const { return block_; }
  std::size_t kernel_size() const { return kernel_size_; }
  std::size_t fft_size() const { return fft_.size(); }

  // in and out: block() samples each (they may be the same array).
  void process(std::span<const float> in, std::span<float> out);
  // Forgets the input so far (the tail still due), as if newly constructed.
  void reset();

 private:
  std::size_t block_, kernel_size_;
  RealFft fft_;
  std::vector<std::complex<float>> kernel_spectrum_, spectrum_;
  std::vector<float> frame_;  // one FFT frame: the zero-padded input block, then the filtered block
  std::vector<float> tail_;   // what earlier blocks still add to the coming samples
};

}  // namespace percept::dsp
