// Block accumulation, the swappable alternative to a histogram of per-window peaks (issue 5): the
// weighted cross-power spectra X0·conj(X1) of every gated window of a `period` are summed before
// anything is picked. One peak of the summed correlation gives one direction per block, and the
// whole correlation, read along θ = arccos(c·τ/d), gives a likelihood over the angle bins. Summing
// first lets the direct path, which is the same in every window, add up coherently while
// reflections and noise, which move from window to window, do not; a histogram of per-window peaks
// instead lets every window's wrong peak vote.
//
// Blocks are timed like doa_histogram's periods (algorithms.md §A3, conventions.md): they start at
// t = 0, a window belongs to the block holding its first sample, and a block's outputs are stamped
// at its end T. A block in which the gate let no window through gives an explicit "no evidence"
// histogram and no direction.
#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <memory>

#include "frame_checks.hpp"
#include "gcc.hpp"
#include "gcc_params.hpp"
#include "percept/node.hpp"
#include "percept/period_clock.hpp"
#include "percept/plugin.hpp"

namespace percept::audio {

class GccBlock final : public Node {
 public:
  static constexpr Input<AudioFrame> kFrames{"frames", "windows of two or more channels (pair 0, 1 is used)"};
  static constexpr Input<Flag> kVoice{"voice", "the gate for the same window; unconnected: every window counts"};
  static constexpr Output<DirectionEstimate> kDirection{"direction", "the peak of the block's summed correlation, stamped at its end"};
  static constexpr Output<AngleHistogram> kHistogram{"histogram", "p(A) per block, stamped at the block's end"};
  static NodeContract contract() {
    NodeContract c("gcc_block", "GCC summed over each block of windows: one direction and one angle likelihood per block");
    c.input(kFrames).optional_input(kVoice).output(kDirection).output(kHistogram);
    declare_gcc_params(c);
    return c.param(ParamSpec::real("period", "length of one block").defaults_to(1.0).greater_than(0).in_unit("s"))
        .param(ParamSpec::choice("histogram", {"likelihood", "peak"},
                                 "likelihood: the summed correlation read over every bin; peak: all mass in the bin of the block's peak")
                   .defaults_to("likelihood"))
        .param(ParamSpec::integer("bins", "number of equal bins").defaults_to(18).range(1, 3600))
        .param(ParamSpec::real("min_deg", "lower edge of the first bin").defaults_to(0.0).range(-180, 360).in_unit("deg"))
        .param(ParamSpec::real("max_deg", "upper edge of the last bin (closed)").defaults_to(180.0).range(-180, 360).in_unit("deg"));
  }

  void open(Context& ctx) override {
    options_ = gcc_options_from(ctx);
    pair_ = pair_geometry_from(ctx);
    clock_ = PeriodClock(seconds_to_ns(ctx.param<double>("period")));
    likelihood_ = ctx.param<std::string>("histogram") == "likelihood";
    empty_ = AngleHistogram::uniform(ctx.param<int>("bins"), ctx.param<double>("min_deg"), ctx.param<double>("max_deg"));
    if (empty_.edges_deg.front() >= empty_.edges_deg.back()) ctx.fail("min_deg must be below max_deg");
    // A pair measures θ = arccos(c·τ/d) in [0°, 180°]: bins wholly outside it are never observed.
    for (int b = 0; b < empty_.bins(); ++b)
      empty_.observed[static_cast<std::size_t>(b)] =
          empty_.edges_deg[static_cast<std::size_t>(b) + 1] > 0.0 && empty_.edges_deg[static_cast<std::size_t>(b)] < 180.0 ? 1 : 0;
    // A block is emitted when the first window of a later block arrives, up to one period after its end.
    ctx.set_output_lag(clock_.period());
  }

  void process(Context& ctx) override {
    const Timestamp t = ctx.timestamp();
    const AudioFrame& f = ctx.require(kFrames);
    if (f.channels < 2) ctx.fail(fmt::format("needs at least 2 channels, got {} (check the source's channel selection)", f.channels));
    format_.check(ctx, f);
    check_finite(ctx, f);
    if (!gcc_) {
      rate_ = f.sample_rate;
      options_.max_lag_samples = pair_.lag_limit(0, 1, rate_);
      try {
        gcc_ = std::make_unique<Gcc>(static_cast<int>(f.frames()), rate_, options_);
      } catch (const std::invalid_argument& e) {
        ctx.fail(e.what());
      }
      sum_.assign(gcc_->bins(), {0.0, 0.0});
      clock_.start_at(t);
    }
    if (clock_.skips_periods(t))
      ctx.fail(
          fmt::format("no window for more than one block before t = {} s: the block ending at {} s can no longer be stamped in order "
                      "(the input must carry one frame per window)",
                      format_seconds(t), format_seconds(clock_.end())));
    while (clock_.ended_by(t)) flush(ctx);
    const Flag* voice = ctx.get(kVoice);
    if (ctx.connected(kVoice.name) && (voice == nullptr || !voice->value)) return;
    gcc_->analyze({f.channel(0), f.channel(1)}, ns_to_seconds(t));
    gcc_->cross_spectrum(0, 1, cross_);
    for (std::size_t k = 0; k < cross_.size(); ++k) sum_[k] += std::complex<double>(cross_[k]);
    ++windows_;
  }

  void close(Context& ctx) override {
    if (gcc_ && PeriodClock::may_emit_partial(ctx)) flush(ctx);
  }

 private:
  double azimuth_of(double lag_samples) const {
    const double x = std::clamp(pair_.lag_sign * pair_.speed_of_sound * lag_samples / rate_ / pair_.mic_distance, -1.0, 1.0);
    return std::acos(x) * 180.0 / M_PI;
  }
  double lag_of_azimuth(double deg) const {
    return pair_.lag_sign * pair_.mic_distance * std::cos(deg * M_PI / 180.0) / pair_.speed_of_sound * rate_;
  }

  void flush(Context& ctx) {
    if (windows_ > 0) {
      for (std::size_t k = 0; k < sum_.size(); ++k) cross_[k] = std::complex<float>(sum_[k] / static_cast<double>(windows_));
      const LagEstimate e = gcc_->lag_of(cross_);
      DirectionEstimate d;
      d.azimuth_head_deg = azimuth_of(e.lag_samples);
      d.confidence = std::clamp(e.peak, 0.0, 1.0) * e.sharpness;
      d.evidence = "audio";
      AngleHistogram h = likelihood_ ? likelihood() : peak_histogram(d.azimuth_head_deg);
      if (h.has_evidence) ctx.emit(kDirection, clock_.end(), d);
      ctx.emit(kHistogram, clock_.end(), std::move(h));
    } else {
      ctx.emit(kHistogram, clock_.end(), empty_);  // explicit "no evidence"
    }
    std::fill(sum_.begin(), sum_.end(), std::complex<double>(0.0, 0.0));
    windows_ = 0;
    clock_.advance();
  }

  // Each bin's value is the largest positive correlation at any lag its angles map to (the exact
  // band-limited correlation, sampled every 1/16 sample and at both edges), so the bin holding the
  // block's peak is the most likely one and a bin is not favoured for spanning many lags; normalized
  // over the observed bins.
  AngleHistogram likelihood() const {
    AngleHistogram h = empty_;
    const double reach = options_.max_lag_samples;
    double total = 0.0;
    for (int b = 0; b < h.bins(); ++b) {
      const auto i = static_cast<std::size_t>(b);
      if (!h.observed[i]) continue;
      const double lag_a = lag_of_azimuth(std::max(h.edges_deg[i], 0.0));
      const double lag_b = lag_of_azimuth(std::min(h.edges_deg[i + 1], 180.0));
      const int steps = std::max(1, static_cast<int>(std::ceil(std::fabs(lag_a - lag_b) * 16)));
      double best = 0.0;
      for (int s = 0; s <= steps; ++s) {
        const double lag = lag_a + (lag_b - lag_a) * s / steps;
        if (std::fabs(lag) <= reach + 1e-9) best = std::max(best, gcc_->exact_correlation(cross_, lag));
      }
      h.probability[i] = best;
      total += best;
    }
    if (!(total > 0)) return empty_;
    for (double& p : h.probability) p /= total;
    h.has_evidence = true;
    return h;
  }

  AngleHistogram peak_histogram(double azimuth_deg) const {
    AngleHistogram h = empty_;
    const int bin = h.bin_of(azimuth_deg);
    if (bin < 0) return h;  // the peak lies outside the histogram's range: no evidence inside it
    h.probability[static_cast<std::size_t>(bin)] = 1.0;
    h.has_evidence = true;
    return h;
  }

  GccOptions options_;
  PairGeometry pair_;
  PeriodClock clock_;
  bool likelihood_ = true;
  int rate_ = 0;
  std::int64_t windows_ = 0;
  FrameFormat format_;
  AngleHistogram empty_;
  std::unique_ptr<Gcc> gcc_;
  std::vector<std::complex<float>> cross_;
  std::vector<std::complex<double>> sum_;
};

PERCEPT_REGISTER_NODE(GccBlock);

}  // namespace percept::audio
