#include "percept/dsp/convolution.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace percept::dsp {

OverlapAddConvolver::OverlapAddConvolver(std::span<const float> kernel, std::size_t block, FftBackend backend)
    : block_(block), kernel_size_(kernel.size()), fft_(good_fft_size(block + std::max<std::size_t>(kernel.size(), 1) - 1), backend) {
  if (kernel.empty()) throw std::invalid_argument("OverlapAddConvolver: the kernel is empty");
  if (block == 0) throw std::invalid_argument("OverlapAddConvolver: the block size must be positive");
  kernel_spectrum_.resize(fft_.bins());
  spectrum_.resize(fft_.bins());
  frame_.assign(fft_.size(), 0.0f);
  std::copy(kernel.begin(), kernel.end(), frame_.begin());
  fft_.forward(frame_, kernel_spectrum_);
  tail_.assign(fft_.size(), 0.0f);
}

void OverlapAddConvolver::process(std::span<const float> in, std::span<float> out) {
  if (in.size() != block_ || out.size() != block_)
    throw std::invalid_argument("OverlapAddConvolver::process: expected blocks of " + std::to_string(block_) + " samples, got " +
                                std::to_string(in.size()) + " in and " + std::to_string(out.size()) + " out");
  std::copy(in.begin(), in.end(), frame_.begin());
  std::fill(frame_.begin() + static_cast<std::ptrdiff_t>(block_), frame_.end(), 0.0f);
  fft_.forward(frame_, spectrum_);
  for (std::size_t k = 0; k < spectrum_.size(); ++k) spectrum_[k] *= kernel_spectrum_[k];
  fft_.inverse(spectrum_, frame_);
  // The filtered block spans block + kernel − 1 ≤ fft_size samples: its first `block` are due now,
  // the rest joins the tail.
  const std::size_t span = block_ + kernel_size_ - 1;
  for (std::size_t i = 0; i < span; ++i) tail_[i] += frame_[i];
  std::copy(tail_.begin(), tail_.begin() + static_cast<std::ptrdiff_t>(block_), out.begin());
  std::copy(tail_.begin() + static_cast<std::ptrdiff_t>(block_), tail_.end(), tail_.begin());
  std::fill(tail_.end() - static_cast<std::ptrdiff_t>(block_), tail_.end(), 0.0f);
}

void OverlapAddConvolver::reset() { std::fill(tail_.begin(), tail_.end(), 0.0f); }

std::vector<float> fft_convolve(std::span<const float> a, std::span<const float> b, FftBackend backend) {
  if (a.empty() || b.empty()) return {};
  // Convolution commutes: stream the longer input through the shorter one.
  const std::span<const float> signal = a.size() >= b.size() ? a : b;
  const std::span<const float> kernel = a.size() >= b.size() ? b : a;
  const std::size_t m = kernel.size(), total = signal.size() + m - 1;

  // Work ≈ number of blocks × 2 FFTs of size N; candidates from one block holding everything down to
  // blocks barely longer than the kernel.
  auto work = [&](std::size_t block) {
    const double n = static_cast<double>(good_fft_size(block + m - 1));
    const double blocks = std::ceil(static_cast<double>(total) / static_cast<double>(block));
    return blocks * (n * std::log2(std::max(n, 2.0)) + n);
  };
  std::size_t best_block = good_fft_size(total) - m + 1;
  double best_work = work(best_block);
  for (std::size_t n = 16; n < good_fft_size(total); n *= 2) {
    if (n < 2 * m) continue;
    const std::size_t block = n - m + 1;
    if (const double w = work(block); w < best_work) {
      best_work = w;
      best_block = block;
    }
  }

  OverlapAddConvolver conv(kernel, best_block, backend);
  std::vector<float> out(total), in(best_block), piece(best_block);
  for (std::size_t start = 0; start < total; start += best_block) {
    std::fill(in.begin(), in.end(), 0.0f);
    if (start < signal.size()) {
      const std::size_t count = std::min(best_block, signal.size() - start);
      std::copy_n(signal.begin() + static_cast<std::ptrdiff_t>(start), count, in.begin());
    }
    conv.process(in, piece);
    std::copy_n(piece.begin(), std::min(best_block, total - start), out.begin() + static_cast<std::ptrdiff_t>(start));
  }
  return out;
}

}  // namespace percept::dsp
