// The two FFT backends behind RealFft: FFTW3f (when built with it) and OpenCV's hal::DFT1D, which
// like an FFTW plan factorizes the size and tabulates the twiddles once, at construction. How FFTW's
// plans are chosen (wisdom measured at build time, replayed with FFTW_WISDOM_ONLY) is in fft.hpp.
#include "percept/dsp/fft.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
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

#ifdef PERCEPT_HAVE_BUILTIN_FFT_WISDOM
namespace detail {
// fft_wisdom.cpp in the build tree, written by percept_fft_wisdom (core/dsp/tools/fft_wisdom.cpp).
extern const char kBuiltinFftWisdom[];
}  // namespace detail
#endif

struct RealFft::Impl {
  virtual ~Impl() = default;
  virtual void forward(const float* in, std::complex<float>* out) = 0;
  virtual void inverse(const std::complex<float>* in, float* out) = 0;
  virtual void inverse_unscaled(std::complex<float>* in, float* out) = 0;
  virtual bool from_wisdom() const { return false; }
};

namespace {

// OpenCV packs a real transform as CCS: Re X0, (Re Xk, Im Xk) for 0 < k < N/2, then Re X(N/2) when
// N is even; unpacking and packing cost O(N) next to the O(N log N) transform. For odd N the forward
// transform runs as a complex one and uses its destination as scratch: it writes 2N values, the CCS
// starting at the second (as OpenCV's own row loop, which offsets odd rows by one, expects).
class OpenCvFft final : public RealFft::Impl {
 public:
  explicit OpenCvFft(std::size_t n) : n_(n), offset_(n % 2 == 1 && n > 1 ? 1 : 0), packed_(2 * n + 2), real_(2 * n + 2) {
    forward_ = cv::hal::DFT1D::create(len(), 1, CV_32F, CV_HAL_DFT_REAL_OUTPUT);
    inverse_ = cv::hal::DFT1D::create(len(), 1, CV_32F, CV_HAL_DFT_INVERSE | CV_HAL_DFT_REAL_OUTPUT | CV_HAL_DFT_SCALE);
  }

  void forward(const float* in, std::complex<float>* out) override {
    std::memcpy(real_.data(), in, n_ * sizeof(float));
    forward_->apply(reinterpret_cast<const uchar*>(real_.data()), reinterpret_cast<uchar*>(packed_.data()));
    const float* ccs = packed_.data() + offset_;
    out[0] = {ccs[0], 0.0f};
    for (std::size_t k = 1; 2 * k < n_; ++k) out[k] = {ccs[2 * k - 1], ccs[2 * k]};
    if (n_ % 2 == 0 && n_ > 1) out[n_ / 2] = {ccs[n_ - 1], 0.0f};
  }

  void inverse(const std::complex<float>* in, float* out) override { run_inverse(*inverse_, in, out); }

  void inverse_unscaled(std::complex<float>* in, float* out) override {
    if (!inverse_unscaled_) inverse_unscaled_ = cv::hal::DFT1D::create(len(), 1, CV_32F, CV_HAL_DFT_INVERSE | CV_HAL_DFT_REAL_OUTPUT);
    run_inverse(*inverse_unscaled_, in, out);
  }

 private:
  int len() const { return static_cast<int>(n_); }

  void run_inverse(cv::hal::DFT1D& dft, const std::complex<float>* in, float* out) {
    packed_[0] = in[0].real();
    for (std::size_t k = 1; 2 * k < n_; ++k) {
      packed_[2 * k - 1] = in[k].real();
      packed_[2 * k] = in[k].imag();
    }
    if (n_ % 2 == 0 && n_ > 1) packed_[n_ - 1] = in[n_ / 2].real();
    dft.apply(reinterpret_cast<const uchar*>(packed_.data()), reinterpret_cast<uchar*>(real_.data()));
    std::memcpy(out, real_.data(), n_ * sizeof(float));
  }

  std::size_t n_, offset_;
  std::vector<float> packed_, real_;  // 2N + 2: room for the odd sizes' scratch
  cv::Ptr<cv::hal::DFT1D> forward_, inverse_, inverse_unscaled_;
};

#ifdef PERCEPT_HAVE_FFTW
// FFTW's planner is not thread-safe. The mutex covers the threads of this library copy; every copy of
// percept_dsp (it is static, linked into several plugins) also asks FFTW to lock its own planner.
std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

struct FftwSetup {
  bool wisdom = false;  // wisdom was imported: plan with FFTW_WISDOM_ONLY first
  std::string source;   // for fft_wisdom_source()
};

// Once per library copy: FFTW's planner lock, then this process's wisdom (fft.hpp: the environment's
// PERCEPT_FFT_WISDOM, else the wisdom built in).
const FftwSetup& fftw_setup() {
  static const FftwSetup setup = [] {
#ifdef PERCEPT_HAVE_FFTW_THREADS
    fftwf_make_planner_thread_safe();
#endif
    std::lock_guard lock(fftw_planner_mutex());
    FftwSetup s;
    const char* env = std::getenv("PERCEPT_FFT_WISDOM");
    if (env != nullptr && *env != '\0') {
      const std::string value(env);
      if (value == "none") {
        s.source = "none (PERCEPT_FFT_WISDOM=none: FFTW_ESTIMATE plans)";
      } else if (fftwf_import_wisdom_from_filename(env) != 0) {
        s.wisdom = true;
        s.source = "wisdom file " + value + " (PERCEPT_FFT_WISDOM)";
      } else {
        s.source = "none (PERCEPT_FFT_WISDOM=" + value + " is not a readable FFTW " + fftwf_version + " wisdom file: FFTW_ESTIMATE plans)";
        std::fprintf(stderr, "percept_dsp: %s\n", s.source.c_str());
      }
      return s;
    }
#ifdef PERCEPT_HAVE_BUILTIN_FFT_WISDOM
    if (detail::kBuiltinFftWisdom[0] != '\0' && fftwf_import_wisdom_from_string(detail::kBuiltinFftWisdom) != 0) {
      s.wisdom = true;
      s.source = "built-in wisdom (measured at build time)";
      return s;
    }
#endif
    s.source = "none (this build has no FFTW wisdom: FFTW_ESTIMATE plans)";
    return s;
  }();
  return setup;
}

// Imported while this library copy is loaded, before any of its threads can plan: the dynamic loader
// runs static initializers one library at a time, so no other copy plans meanwhile either (FFTW's
// planner lock does not cover wisdom import).
[[maybe_unused]] const bool kFftwReadyAtLoad = (fftw_setup(), true);

// FFTW may run a plan on other arrays than those it was made for if their SIMD alignment is the same.
bool aligned_as(const void* p, const void* planned) {
  return fftwf_alignment_of(static_cast<float*>(const_cast<void*>(p))) ==
         fftwf_alignment_of(static_cast<float*>(const_cast<void*>(planned)));
}
bool disjoint(const void* a, std::size_t a_bytes, const void* b, std::size_t b_bytes) {
  const auto x = reinterpret_cast<std::uintptr_t>(a), y = reinterpret_cast<std::uintptr_t>(b);
  return x + a_bytes <= y || y + b_bytes <= x;
}

class FftwFft final : public RealFft::Impl {
 public:
  // measure: plan with FFTW_PATIENT (timing them), for measure_fft_wisdom(); otherwise from wisdom only.
  FftwFft(std::size_t n, bool measure) : n_(n) {
    const FftwSetup& setup = fftw_setup();
    std::lock_guard lock(fftw_planner_mutex());
    // Aligned buffers owned here: the plans are made for them (so they may use SIMD codelets), and
    // caller arrays of another alignment are copied through them.
    real_ = fftwf_alloc_real(n);
    spectrum_ = fftwf_alloc_complex(n / 2 + 1);
    if (real_ == nullptr || spectrum_ == nullptr) {
      release();
      throw std::bad_alloc();
    }
    const int len = static_cast<int>(n);
    // The same flags when measuring and when replaying, but the patience: wisdom is keyed by them.
    // r2c preserves its input by default, c2r destroys it.
    if (measure) {
      forward_ = fftwf_plan_dft_r2c_1d(len, real_, spectrum_, FFTW_PATIENT);
      inverse_ = fftwf_plan_dft_c2r_1d(len, spectrum_, real_, FFTW_PATIENT);
    } else if (setup.wisdom) {
      // Patient-level wisdom only, never timing: in-process FFTW_ESTIMATE (or MEASURE) wisdom cannot
      // satisfy it.
      forward_ = fftwf_plan_dft_r2c_1d(len, real_, spectrum_, FFTW_WISDOM_ONLY | FFTW_PATIENT);
      inverse_ = fftwf_plan_dft_c2r_1d(len, spectrum_, real_, FFTW_WISDOM_ONLY | FFTW_PATIENT);
      from_wisdom_ = forward_ != nullptr && inverse_ != nullptr;
    }
    // No wisdom for this size (or it needs codelets this CPU lacks): FFTW_ESTIMATE, also timing-free.
    if (forward_ == nullptr) forward_ = fftwf_plan_dft_r2c_1d(len, real_, spectrum_, FFTW_ESTIMATE);
    if (inverse_ == nullptr) inverse_ = fftwf_plan_dft_c2r_1d(len, spectrum_, real_, FFTW_ESTIMATE);
    if (forward_ == nullptr || inverse_ == nullptr) {
      release();
      throw std::runtime_error("FFTW could not plan a real FFT of size " + std::to_string(n));
    }
  }
  ~FftwFft() override {
    std::lock_guard lock(fftw_planner_mutex());
    release();
  }

  bool from_wisdom() const override { return from_wisdom_; }

  void forward(const float* in, std::complex<float>* out) override {
    auto* dst = reinterpret_cast<fftwf_complex*>(out);
    const bool out_ok = aligned_as(out, spectrum_);
    if (aligned_as(in, real_) && out_ok && disjoint(in, n_ * sizeof(float), out, bins() * sizeof(fftwf_complex))) {
      fftwf_execute_dft_r2c(forward_, const_cast<float*>(in), dst);  // r2c leaves its input as it was
      return;
    }
    std::memcpy(real_, in, n_ * sizeof(float));
    fftwf_execute_dft_r2c(forward_, real_, out_ok ? dst : spectrum_);
    if (!out_ok) std::memcpy(static_cast<void*>(out), spectrum_, bins() * sizeof(fftwf_complex));
  }

  void inverse(const std::complex<float>* in, float* out) override {
    // c2r overwrites its input, and this one is const: always through spectrum_.
    std::memcpy(spectrum_, static_cast<const void*>(in), bins() * sizeof(fftwf_complex));
    float* dst = aligned_as(out, real_) ? out : real_;
    fftwf_execute_dft_c2r(inverse_, spectrum_, dst);
    const float scale = 1.0f / static_cast<float>(n_);
    for (std::size_t i = 0; i < n_; ++i) out[i] = dst[i] * scale;
  }

  void inverse_unscaled(std::complex<float>* in, float* out) override {
    auto* src = reinterpret_cast<fftwf_complex*>(in);
    if (!aligned_as(in, spectrum_) || !disjoint(in, bins() * sizeof(fftwf_complex), out, n_ * sizeof(float))) {
      std::memcpy(spectrum_, static_cast<const void*>(in), bins() * sizeof(fftwf_complex));
      src = spectrum_;
    }
    const bool out_ok = aligned_as(out, real_);
    fftwf_execute_dft_c2r(inverse_, src, out_ok ? out : real_);
    if (!out_ok) std::memcpy(out, real_, n_ * sizeof(float));
  }

 private:
  std::size_t bins() const { return n_ / 2 + 1; }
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
  bool from_wisdom_ = false;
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

void check_size(std::size_t n) {
  if (n == 0) throw std::invalid_argument("RealFft: the size must be positive");
  if (n > static_cast<std::size_t>(1) << 30) throw std::invalid_argument("RealFft: size " + std::to_string(n) + " is too large");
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

std::string fft_wisdom_source() {
#ifdef PERCEPT_HAVE_FFTW
  return fftw_setup().source;
#else
  return "none (built without FFTW: OpenCV's DFT)";
#endif
}

std::string measure_fft_wisdom(std::span<const std::size_t> sizes) {
#ifdef PERCEPT_HAVE_FFTW
  for (std::size_t n : sizes) check_size(n);
  fftw_setup();
  {
    std::lock_guard lock(fftw_planner_mutex());
    fftwf_forget_wisdom();
  }
  for (std::size_t n : sizes) FftwFft plans(n, /*measure=*/true);
  std::lock_guard lock(fftw_planner_mutex());
  char* text = fftwf_export_wisdom_to_string();
  std::string wisdom = text != nullptr ? text : "";
  std::free(text);  // FFTW allocates it with malloc
  return wisdom;
#else
  (void)sizes;
  return {};
#endif
}

RealFft::RealFft(std::size_t n, FftBackend backend) : n_(n), backend_(resolve(backend)) {
  check_size(n);
  if (!fft_backend_available(backend_))
    throw std::invalid_argument("RealFft: this build has no FFTW backend (configure with PERCEPT_USE_FFTW=ON and fftw3f installed)");
#ifdef PERCEPT_HAVE_FFTW
  if (backend_ == FftBackend::kFftw) {
    impl_ = std::make_unique<FftwFft>(n, /*measure=*/false);
    return;
  }
#endif
  impl_ = std::make_unique<OpenCvFft>(n);
}

RealFft::~RealFft() = default;
RealFft::RealFft(RealFft&&) noexcept = default;
RealFft& RealFft::operator=(RealFft&&) noexcept = default;

bool RealFft::planned_from_wisdom() const { return impl_ != nullptr && impl_->from_wisdom(); }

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

void RealFft::inverse_unscaled_destroying_input(std::span<std::complex<float>> in, std::span<float> out) {
  if (in.size() != bins() || out.size() != n_)
    throw std::invalid_argument("RealFft::inverse_unscaled_destroying_input: expected " + std::to_string(bins()) + " bins and " +
                                std::to_string(n_) + " samples, got " + std::to_string(in.size()) + " and " + std::to_string(out.size()));
  impl_->inverse_unscaled(in.data(), out.data());
}

}  // namespace percept::dsp
