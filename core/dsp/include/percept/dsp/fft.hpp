// Real FFT of a fixed size, planned once, shared by the simulator and the audio plugins.
//
//   RealFft fft(1024);                       // plan once (in a node's open())
//   std::vector<std::complex<float>> X(fft.bins());
//   fft.forward(frame, X);                    // X[k] = Σ x[n]·e^{−2πi·kn/N}, k = 0 … N/2
//   fft.inverse(X, frame);                    // back to x: the inverse includes the 1/N
//
// Backends. FFTW3f (GPL) when the build has PERCEPT_USE_FFTW=ON and found fftw3f; OpenCV's DFT
// (Apache-2.0) otherwise, and always selectable at run time. With either backend the same input gives
// bit-identical output, in every run of one build (the pipelines' determinism rests on it).
//
// FFTW plans: measured once, at build time, then only replayed. FFTW_MEASURE and FFTW_PATIENT pick
// plans by timing them, so two runs that each planned that way could pick different algorithms and
// differ in the last bits (platform-facts.md §FFT). So the build runs `percept_fft_wisdom` once
// (core/dsp/tools/fft_wisdom.cpp: FFTW_PATIENT, through the same planning code as RealFft, for the
// sizes in the cache variable PERCEPT_FFT_WISDOM_SIZES, by default the powers of two 64 … 16384) and
// compiles the wisdom it exports into percept_dsp itself. Every copy of percept_dsp (it is static,
// linked into several plugins) therefore carries the same wisdom, found without any file lookup, in
// the build tree and in an installed SDK alike. At run time RealFft plans with FFTW_WISDOM_ONLY |
// FFTW_PATIENT, which makes a plan only from patient-level wisdom and never times anything; a size the
// wisdom does not cover (or wisdom whose codelets this CPU lacks) falls back to FFTW_ESTIMATE, also
// timing-free. Hence every run of one build uses the same plans. Two builds may embed different
// wisdom (it was measured), so their outputs may differ in the last bits; PERCEPT_FFT_WISDOM=none
// in the environment plans everything with FFTW_ESTIMATE (the planner before wisdom), and
// PERCEPT_FFT_WISDOM=/path/file replays a wisdom file instead (`percept_fft_wisdom -o FILE` writes one
// for the machine at hand). The environment is read once per process, when the library is loaded.
// Cost of the wisdom: ~20 s of build time for the default sizes, nothing at run time but its import.
//
// Zero-copy. FFTW runs on the caller's arrays when they have the alignment the plans were made for
// (FftVector below, or any 64-byte aligned array); otherwise the data goes through RealFft's own
// aligned buffers. Either way the same plan runs, so the results do not depend on alignment.
//
// Threading. Planning is serialized: per library copy by a mutex, across copies by FFTW's own planner
// lock (fftw3f_threads); the wisdom is imported while the library is loaded (static initialization,
// which the dynamic loader serializes), so no plan races it. One RealFft holds scratch buffers: use one
// instance per thread (two instances may run concurrently).
#pragma once

#include <complex>
#include <cstddef>
#include <memory>
#include <new>
#include <span>
#include <string>
#include <vector>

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

// Where this process's FFTW plans come from: "built-in wisdom (…)", "wisdom file PATH", or "none …"
// (FFTW_ESTIMATE only: no FFTW, PERCEPT_FFT_WISDOM=none, a file that could not be read, or a build
// without wisdom).
std::string fft_wisdom_source();

// FFTW only: plans real FFTs of these sizes with FFTW_PATIENT, exactly as RealFft plans them, and
// returns the FFTW wisdom text (empty without FFTW). It forgets this process's FFTW wisdom first, so
// the text holds this measurement only; RealFfts made afterwards in this process plan from it. It
// times the transforms (seconds per size): the build runs it once, a pipeline never should.
std::string measure_fft_wisdom(std::span<const std::size_t> sizes);

// An allocator aligned for every SIMD instruction set FFTW uses (64 bytes): arrays from it let
// RealFft run FFTW on them directly, without copying through its own buffers.
inline constexpr std::size_t kFftAlignment = 64;
template <class T>
struct FftAllocator {
  using value_type = T;
  FftAllocator() = default;
  template <class U>
  FftAllocator(const FftAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new (n * sizeof(T), std::align_val_t{kFftAlignment})); }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete (p, std::align_val_t{kFftAlignment}); }
  template <class U>
  bool operator==(const FftAllocator<U>&) const noexcept {
    return true;
  }
};
template <class T>
using FftVector = std::vector<T, FftAllocator<T>>;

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
  // True when FFTW made this transform's plans from wisdom; false for FFTW_ESTIMATE plans and OpenCV.
  bool planned_from_wisdom() const;

  // in: size() samples; out: bins() values. Throws std::invalid_argument on other sizes.
  void forward(std::span<const float> in, std::span<std::complex<float>> out);
  // in: bins() values, out: size() samples, scaled by 1/size() so that inverse(forward(x)) = x. The
  // imaginary parts of bin 0 and (for even sizes) bin N/2 are ignored, as for any real signal.
  void inverse(std::span<const std::complex<float>> in, std::span<float> out);
  // The same transform without the 1/size() (out = size() × inverse(in)), for callers that fold it
  // into a later normalization, and allowed to overwrite `in` (FFTW's complex-to-real transform uses
  // its input as scratch): `in` holds garbage afterwards. With FftVector arrays nothing is copied.
  void inverse_unscaled_destroying_input(std::span<std::complex<float>> in, std::span<float> out);

  struct Impl;

 private:
  std::size_t n_ = 0;
  FftBackend backend_ = FftBackend::kDefault;
  std::unique_ptr<Impl> impl_;
};

}  // namespace percept::dsp
