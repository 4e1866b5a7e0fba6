// The acoustic DoA histogram p(A) (algorithms.md §A3; seed 000 §4.3): the gated per-window
// estimates of each `period` are counted into equal angle bins and normalized. A period's histogram
// is stamped at its end T and covers [T − period, T); periods start at t = 0, so the audio and the
// visual histograms of one second carry the same stamp. A period in which no window passed the gate
// gives an explicit "no evidence" histogram.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>

#include "percept/node.hpp"
#include "percept/period_clock.hpp"
#include "percept/plugin.hpp"

namespace percept::audio {

class DoaHistogram final : public Node {
 public:
  static constexpr Input<DirectionEstimate> kDirection{"direction", "one estimate per window"};
  static constexpr Input<Flag> kVoice{"voice", "the gate for the same window; unconnected: every window counts"};
  static constexpr Output<AngleHistogram> kHistogram{"histogram", "p(A) per period, stamped at the period's end"};
  static NodeContract contract() {
    return NodeContract("doa_histogram", "accumulates gated direction estimates into a normalized angle histogram per period")
        .input(kDirection)
        .optional_input(kVoice)
        .output(kHistogram)
        .param(ParamSpec::real("period", "length of one histogram").defaults_to(1.0).greater_than(0).in_unit("s"))
        .param(ParamSpec::integer("bins", "number of equal bins").defaults_to(18).range(1, 3600))
        .param(ParamSpec::real("min_deg", "lower edge of the first bin").defaults_to(0.0).range(-180, 360).in_unit("deg"))
        .param(ParamSpec::real("max_deg", "upper edge of the last bin (closed)").defaults_to(180.0).range(-180, 360).in_unit("deg"))
        .param(ParamSpec::choice("weighting", {"count", "confidence"}, "what each accepted estimate adds to its bin").defaults_to("count"))
        .param(
            ParamSpec::real_list("observed_deg",
                                 "[low, high]: the directions the estimator can report (a microphone pair: [0, 180]); bins wholly outside "
                                 "are marked unobserved, so fusion reads their emptiness as no evidence; empty: the whole histogram")
                .defaults_to(std::vector<double>{})
                .range(-180, 360)
                .in_unit("deg"));
  }

  void open(Context& ctx) override {
    clock_ = PeriodClock(seconds_to_ns(ctx.param<double>("period")));
    empty_ = AngleHistogram::uniform(ctx.param<int>("bins"), ctx.param<double>("min_deg"), ctx.param<double>("max_deg"));
    if (empty_.edges_deg.front() >= empty_.edges_deg.back()) ctx.fail("min_deg must be below max_deg");
    by_confidence_ = ctx.param<std::string>("weighting") == "confidence";
    mark_observed(ctx);
    current_ = empty_;
    // A period's histogram is emitted when the first window of a later period arrives, up to one
    // period after the period's end.
    ctx.set_output_lag(clock_.period());
  }

  void process(Context& ctx) override {
    const Timestamp t = ctx.timestamp();
    clock_.start_at(t);
    if (clock_.skips_periods(t))
      ctx.fail(
          fmt::format("no estimate for more than one period before t = {} s: the histogram of the period ending at {} s can no "
                      "longer be stamped in order (the input must carry one estimate per window)",
                      format_seconds(t), format_seconds(clock_.end())));
    while (clock_.ended_by(t)) flush(ctx);
    const DirectionEstimate* d = ctx.get(kDirection);
    const Flag* voice = ctx.get(kVoice);
    const bool accepted = d != nullptr && (!ctx.connected(kVoice.name) || (voice != nullptr && voice->value));
    if (!accepted) return;
    if (!std::isfinite(d->azimuth_head_deg))
      ctx.fail(fmt::format("the direction estimate at t = {} s has a non-finite azimuth ({})", format_seconds(t), d->azimuth_head_deg));
    if (by_confidence_ && !(d->confidence >= 0 && std::isfinite(d->confidence)))
      ctx.fail(fmt::format("the direction estimate at t = {} s has confidence {}; `weighting: confidence` needs a finite value ≥ 0",
                           format_seconds(t), d->confidence));
    const bool ranged = observed_high_ > observed_low_;
    if (ranged && (d->azimuth_head_deg < observed_low_ || d->azimuth_head_deg > observed_high_))
      ctx.fail(
          fmt::format("the direction estimate at t = {} s points to {}°, outside `observed_deg` [{}, {}]: widen `observed_deg` to "
                      "the estimator's range",
                      format_seconds(t), d->azimuth_head_deg, observed_low_, observed_high_));
    // The range is closed: an estimate at its upper end (a pair's 180°) counts in the last bin the
    // range covers, not in the unobserved one that starts there.
    const double at = ranged && d->azimuth_head_deg >= observed_high_ ? std::nextafter(observed_high_, observed_low_) : d->azimuth_head_deg;
    const int bin = current_.bin_of(at);
    if (bin < 0) return;
    current_.probability[static_cast<std::size_t>(bin)] += by_confidence_ ? d->confidence : 1.0;
    seen_any_ = true;
  }

  void close(Context& ctx) override {
    if (clock_.started() && PeriodClock::may_emit_partial(ctx)) flush(ctx);
  }

 private:
  void mark_observed(Context& ctx) {
    const auto range = ctx.param<std::vector<double>>("observed_deg");
    if (range.empty()) return;
    if (range.size() != 2 || !(range[0] < range[1]))
      ctx.fail(fmt::format("`observed_deg` expects [low, high] with low < high, got [{}]", fmt::join(range, ", ")));
    observed_low_ = range[0];
    observed_high_ = range[1];
    bool any = false;
    for (int b = 0; b < empty_.bins(); ++b) {
      const auto i = static_cast<std::size_t>(b);
      empty_.observed[i] = empty_.edges_deg[i + 1] > observed_low_ && empty_.edges_deg[i] < observed_high_ ? 1 : 0;
      any = any || empty_.observed[i] != 0;
    }
    if (!any)
      ctx.fail(fmt::format("`observed_deg` [{}, {}] overlaps no bin of the histogram's [{}, {}]", observed_low_, observed_high_,
                           empty_.edges_deg.front(), empty_.edges_deg.back()));
  }

  void flush(Context& ctx) {
    double total = 0;
    for (double v : current_.probability) total += v;
    if (seen_any_ && total > 0) {
      for (double& v : current_.probability) v /= total;
      current_.has_evidence = true;
    } else {
      current_ = empty_;  // explicit "no evidence"
    }
    ctx.emit(kHistogram, clock_.end(), current_);
    current_ = empty_;
    seen_any_ = false;
    clock_.advance();
  }

  PeriodClock clock_;
  bool seen_any_ = false, by_confidence_ = false;
  double observed_low_ = 0, observed_high_ = 0;
  AngleHistogram empty_, current_;
};

PERCEPT_REGISTER_NODE(DoaHistogram);

}  // namespace percept::audio
