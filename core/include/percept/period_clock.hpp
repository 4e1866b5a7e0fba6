// Fixed periods [k·period, (k+1)·period) on a stream's own time, for nodes that gather their inputs
// over a period and emit one result stamped at its end (angle histograms, GCC blocks):
//
//   void open(Context& ctx) override { ctx.set_output_lag(clock_.period()); }  // results come late
//   void process(Context& ctx) override {
//     const Timestamp t = ctx.timestamp();
//     clock_.start_at(t);
//     if (clock_.skips_periods(t)) ...                 // fail, or warn and clock_.skip_to(t)
//     while (clock_.ended_by(t)) emit_result(ctx);     // stamped clock_.end(), then clock_.advance()
//     ...add the input to the current period...
//   }
//   void close(Context& ctx) override { if (PeriodClock::may_emit_partial(ctx)) emit_result(ctx); }
#pragma once

#include "percept/node.hpp"
#include "percept/time.hpp"

namespace percept {

class PeriodClock {
 public:
  explicit PeriodClock(Timestamp period = kNanosPerSecond) : period_(period) {}

  Timestamp period() const { return period_; }
  bool started() const { return started_; }
  // The end of the current period: the stamp of its result.
  Timestamp end() const { return end_; }

  // The first input starts the clock at the period that holds it.
  void start_at(Timestamp t) {
    if (started_) return;
    end_ = floor_of(t) + period_;
    started_ = true;
  }
  // True when the current period ended at or before t: emit its result, then advance().
  bool ended_by(Timestamp t) const { return started_ && t >= end_; }
  void advance() { end_ += period_; }
  // True when an input at t comes more than a period after the current period's end: results of
  // the periods before t's could no longer be stamped in order (the output lag is one period).
  bool skips_periods(Timestamp t) const { return started_ && t - end_ > period_; }
  // Passes over the periods before the one that holds t, for a node that tolerates gaps.
  void skip_to(Timestamp t) { end_ = floor_of(t); }

  // A period still open at close() is emitted only when the stream ended: a run that was stopped or
  // failed mid-period never saw that period whole, and its result would look like a complete one.
  static bool may_emit_partial(const Context& ctx) { return ctx.close_reason() == CloseReason::kEndOfStream; }

 private:
  Timestamp floor_of(Timestamp t) const {
    const Timestamp r = t % period_;
    return t - (r < 0 ? r + period_ : r);
  }

  Timestamp period_;
  Timestamp end_ = 0;
  bool started_ = false;
};

}  // namespace percept
