// The two FFT backends behind RealFft: FFTW3f (when built with it) and OpenCV's hal::DFT1D, which
// like an FFTW plan factorizes the size and tabulates the twiddles once, at construction.
#include "percept/dsp/fft.hpp"

#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/hal/hal.hpp>

#ifdef PERCEPT_HAVE_FFTW
#include <fftw3.h>
#endif

namespace percept::dsp {

struct RealFft::Impl {
  virtual ~Impl() = default;
  virtual void forward(const float* in, std::complex<float>* out) = 0;
  virtual void inverse(const std::complex<float>* in, float* out) = 0;
};

namespace {

// OpenCV packs a real transform as CCS: Re X0, (Re Xk, Im Xk) for 0 < k < N/2, then Re X(N/2) when
// N is even; unpacking and packing cost O(N) next to the O(N log N) transform. For odd N the forward
// transform runs as a complex one and uses its destination as scratch: it writes 2N values, the CCS
// starting at the second (as OpenCV's own row loop, which offsets odd rows by one, expects).
class OpenCvFft final : public RealFft::Impl {
 public:
  explicit OpenCvFft(std::size_t n) : n_(n), offset_(n % 2 == 1 && n > 1 ? 1 : 0), packed_(2 * n + 2), real_(2 * n + 2) {
    const int len = static_cast<int>(n);
    forward_ = cv::hal::DFT1D::create(len, 1, CV_32F, CV_HAL_DFT_REAL_OUTPUT);
    inverse_ = cv::hal::DFT1D::create(len, 1, CV_32F, CV_HAL_DFT_INVERSE | CV_HAL_DFT_REAL_OUTPUT | CV_HAL_DFT_SCALE);
  }

  void forward(const float* in, std::complex<float>* out) override {
    std::memcpy(real_.data(), in, n_ * sizeof(float));
    forward_->apply(reinterpret_cast<const uchar*>(real_.data()), reinterpret_cast<uchar*>(packed_.data()));
    const float* ccs = packed_.data() + offset_;
    out[0] = {ccs[0], 0.0f};
    for (std::size_t k = 1; 2 * k < n_; ++k) out[k] = {ccs[2 * k - 1], ccs[2 * k]};
    if (n_ % 2 == 0 && n_ > 1) out[n_ / 2] = {ccs[n_ - 1], 0.0f};
  }

  void inverse(const std::complex<float>* in, float* out) override {
    packed_[0] = in[0].real();
    for (std::size_t k = 1; 2 * k < n_; ++k) {
      packed_[2 * k - 1] = in[k].real();
      packed_[2 * k] = in[k].imag();
    }
    if (n_ % 2 == 0 && n_ > 1) packed_[n_ - 1] = in[n_ / 2].real();
    inverse_->apply(reinterpret_cast<const uchar*>(packed_.data()), reinterpret_cast<uchar*>(real_.data()));
    std::memcpy(out, real_.data(), n_ * sizeof(float));
  }

 private:
  std::size_t n_, offset_;
  std::vector<float> packed_, real_;  // 2N + 2: room for the odd sizes' scratch
  cv::Ptr<cv::hal::DFT1D> forward_, inverse_;
};

#ifdef PERCEPT_HAVE_FFTW
// FFTW's planner is not thread-safe. The mutex covers the threads of this library copy; every copy of
// percept_dsp (it is static, linked into several plugins) also asks FFTW to lock its own planner.
std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

class FftwFft final : public RealFft::Impl {
 public:
  explicit FftwFft(std::size_t n) : n_(n) {
#ifdef PERCEPT_HAVE_FFTW_THREADS
    static std::once_flag once;
    std::call_once(once, [] { fftwf_make_planner_thread_safe(); });
#endif
    std::lock_guard lock(fftw_planner_mutex());
    // Aligned buffers owned here: a plan made for them may use SIMD codelets, and copying in and out
    // costs O(N) while letting callers pass any span.
    real_ = fftwf_alloc_real(n);
    spectrum_ = fftwf_alloc_complex(n / 2 + 1);
    if (real_ == nullptr || spectrum_ == nullptr) {
      release();
      throw std::bad_alloc();
    }
    const int len = static_cast<int>(n);
    forward_ = fftwf_plan_dft_r2c_1d(len, real_, spectrum_, FFTW_ESTIMATE);
    inverse_ = fftwf_plan_dft_c2r_1d(len, spectrum_, real_, FFTW_ESTIMATE);
    if (forward_ == nullptr || inverse_ == nullptr) {
      release();
      throw std::runtime_error("FFTW could not plan a real FFT of size " + std::to_string(n));
    }
  }
  ~FftwFft() override {
    std::lock_guard lock(fftw_planner_mutex());
    release();
  }

  void forward(const float* in, std::complex<float>* out) override {
    std::memcpy(real_, in, n_ * sizeof(float));
    fftwf_execute(forward_);
    std::memcpy(static_cast<void*>(out), spectrum_, (n_ / 2 + 1) * sizeof(fftwf_complex));
  }

  void inverse(const std::complex<float>* in, float* out) override {
    // c2r overwrites its input, hence the copy even if the caller's array were aligned.
    std::memcpy(spectrum_, static_cast<const void*>(in), (n_ / 2 + 1) * sizeof(fftwf_complex));
    fftwf_execute(inverse_);
    const float scale = 1.0f / static_cast<float>(n_);
    for (std::size_t i = 0; i < n_; ++i) out[i] = real_[i] * scale;
  }

 private:
  void release() {
    if (forward_ != nullptr) fftwf_destroy_plan(forward_);
    if (inverse_ != nullptr) fftwf_destroy_plan(inverse_);
    if (real_ != nullptr) fftwf_free(real_);
    if (spectrum_ != nullptr) fftwf_free(spectrum_);
    forward_ = inverse_ = nullptr;
    real_ = nullptr;
    spectrum_ = nullptr;
  }

  std::size_t n_;
  float* real_ = nullptr;
  fftwf_complex* spectrum_ = nullptr;
  fftwf_plan forward_ = nullptr;
  fftwf_plan inverse_ = nullptr;
};
#endif

FftBackend resolve(FftBackend backend) {
  if (backend != FftBackend::kDefault) return backend;
#ifdef PERCEPT_HAVE_FFTW
  return FftBackend::kFftw;
#else
  return FftBackend::kOpenCv;
#endif
}

}  // namespace

bool fft_backend_available(FftBackend backend) {
#ifdef PERCEPT_HAVE_FFTW
  (void)backend;
  return true;
#else
  return backend != FftBackend::kFftw;
#endif
}

const char* fft_backend_name(FftBackend backend) { return resolve(backend) == FftBackend::kFftw ? "fftw3f" : "opencv"; }

std::size_t good_fft_size(std::size_t n) {
  if (n <= 1) return 1;
  std::size_t best = 1;
  while (best < n) best *= 2;
  // Every 2^a·3^b·5^c in [n, next power of two]; the smallest wins.
  for (std::size_t p5 = 1; p5 < best; p5 *= 5) {
    for (std::size_t p35 = p5; p35 < best; p35 *= 3) {
      std::size_t m = p35;
      while (m < n) m *= 2;
      if (m < best) best = m;
    }
  }
  return best;
}

RealFft::RealFft(std::size_t n, FftBackend backend) : n_(n), backend_(resolve(backend)) {
  if (n == 0) throw std::invalid_argument("RealFft: the size must be positive");
  if (n > static_cast<std::size_t>(1) << 30) throw std::invalid_argument("RealFft: size " + std::to_string(n) + " is too large");
  if (!fft_backend_available(backend_))
    throw std::invalid_argument("RealFft: this build has no FFTW backend (configure with PERCEPT_USE_FFTW=ON and fftw3f installed)");
#ifdef PERCEPT_HAVE_FFTW
  if (backend_ == FftBackend::kFftw) {
    impl_ = std::make_unique<FftwFft>(n);
    return;
  }
#endif
  impl_ = std::make_unique<OpenCvFft>(n);
}

RealFft::~RealFft() = default;
RealFft::RealFft(RealFft&&) noexcept = default;
RealFft& RealFft::operator=(RealFft&&) noexcept = default;

void RealFft::forward(std::span<const float> in, std::span<std::complex<float>> out) {
  if (in.size() != n_ || out.size() != bins())
    throw std::invalid_argument("RealFft::forward: expected " + std::to_string(n_) + " samples and " + std::to_string(bins()) +
                                " bins, got " + std::to_string(in.size()) + " and " + std::to_string(out.size()));
  impl_->forward(in.data(), out.data());
}

void RealFft::inverse(std::span<const std::complex<float>> in, std::span<float> out) {
  if (in.size() != bins() || out.size() != n_)
    throw std::invalid_argument("RealFft::inverse: expected " + std::to_string(bins()) + " bins and " + std::to_string(n_) +
                                " samples, got " + std::to_string(in.size()) + " and " + std::to_string(out.size()));
  impl_->inverse(in.data(), out.data());
}

}  // namespace percept::dsp
