// Real FFT of a fixed size, planned once, shared by the simulator and the audio plugins.
//
//   RealFft fft(1024);                       // plan once (in a node's open())
//   std::vector<std::complex<float>> X(fft.bins());
//   fft.forward(frame, X);                    // X[k] = Σ x[n]·e^{−2πi·kn/N}, k = 0 … N/2
//   fft.inverse(X, frame);                    // back to x: the inverse includes the 1/N
//
// Backends. FFTW3f (GPL) when the build has PERCEPT_USE_FFTW=ON and found fftw3f; OpenCV's DFT
// (Apache-2.0) otherwise, and always selectable at run time. FFTW plans with FFTW_ESTIMATE, because
// FFTW_MEASURE picks plans by timing them and two runs would then differ in the last bits
// (platform-facts.md); with either backend the same input gives bit-identical output.
//
// Threading. Planning is serialized internally. One RealFft holds scratch buffers: use one instance
// per thread (two instances may run concurrently).
#pragma once

#include <complex>
#include <cstddef>
#include <memory>
#include <span>

namespace percept::dsp {

enum class FftBackend {
  kDefault,  // FFTW when the build has it, else OpenCV
  kFftw,
  kOpenCv,
};

bool fft_backend_available(FftBackend backend);
// "fftw3f" or "opencv"; kDefault names the backend it resolves to.
const char* fft_backend_name(FftBackend backend);

// The smallest size ≥ n whose only prime factors are 2, 3 and 5 (fast for both backends).
std::size_t good_fft_size(std::size_t n);

class RealFft {
 public:
  // Throws std::invalid_argument for n == 0 or an unavailable backend.
  explicit RealFft(std::size_t n, FftBackend backend = FftBackend::kDefault);
  ~RealFft();
  RealFft(RealFft&&) noexcept;
  RealFft& operator=(RealFft&&) noexcept;
  RealFft(const RealFft&) = delete;
  RealFft& operator=(const RealFft&) = delete;

  std::size_t size() const { return n_; }
  std::size_t bins() const { return n_ / 2 + 1; }
  FftBackend backend() const { return backend_; }

  // in: size() samples; out: bins() values. Throws std::invalid_argument on other sizes.
  void forward(std::span<const float> in, std::span<std::complex<float>> out);
  // in: bins() values, out: size() samples, scaled by 1/size() so that inverse(forward(x)) = x. The
  // imaginary parts of bin 0 and (for even sizes) bin N/2 are ignored, as for any real signal.
  void inverse(std::span<const std::complex<float>> in, std::span<float> out);

  struct Impl;

 private:
  std::size_t n_ = 0;
  FftBackend backend_ = FftBackend::kDefault;
  std::unique_ptr<Impl> impl_;
};

}  // namespace percept::dsp
