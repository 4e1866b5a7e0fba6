// What visual_histogram and detections_to_histogram share: the camera file, the bins, the optional
// head pan, and the period clock of conventions.md "Time" (a period's histogram is stamped at its end
// T, covers [T − period, T), periods start at t = 0; it is emitted when the first packet of a later
// period arrives, so the node declares an output lag of one period). The two nodes differ only in
// their input port and in what one box adds to its bin (weight_of).
#pragma once

#include <fmt/format.h>

#include <memory>

#include "azimuth_histogram.hpp"
#include "image_checks.hpp"
#include "percept/node.hpp"
#include "percept/period_clock.hpp"

namespace percept::vision {

class HistogramNode : public Node {
 public:
  static constexpr Input<HeadCommand> kHeadPan{"head_pan", "the head's pan (pan_deg, positive to the left); unconnected: 0"};
  static constexpr Output<AngleHistogram> kHistogram{"histogram", "p(V) per period, stamped at the period's end"};
  static NodeContract with_common(NodeContract c) {
    return c.optional_input(kHeadPan)
        .output(kHistogram)
        .param(ParamSpec::existing_file("camera", "the camera calibration (percept::CameraModel YAML)")
                   .defaults_to("config/cameras/head_camera.yaml"))
        .param(ParamSpec::real("period", "length of one histogram").defaults_to(1.0).greater_than(0).in_unit("s"))
        .param(ParamSpec::choice("frame", {"head", "body"}, "head: the head frame at the period's end; body: head azimuth + pan")
                   .defaults_to("head"))
        .param(ParamSpec::integer("bins", "number of equal bins").defaults_to(18).range(1, 3600))
        .param(ParamSpec::real("min_deg", "lower edge of the first bin").defaults_to(0.0).range(-180, 360).in_unit("deg"))
        .param(ParamSpec::real("max_deg", "upper edge of the last bin (closed)").defaults_to(180.0).range(-180, 360).in_unit("deg"));
  }

  void open(Context& ctx) override {
    clock_ = PeriodClock(seconds_to_ns(ctx.param<double>("period")));
    AngleHistogram empty = AngleHistogram::uniform(ctx.param<int>("bins"), ctx.param<double>("min_deg"), ctx.param<double>("max_deg"));
    if (empty.edges_deg.front() >= empty.edges_deg.back()) ctx.fail("min_deg must be below max_deg");
    camera_path_ = ctx.param<std::string>("camera");
    try {
      CameraModel camera = CameraModel::load(camera_path_);
      if (camera.mounting() != CameraMounting::kHead)
        ctx.fail(fmt::format("param 'camera': '{}' describes a {} camera; azimuth histograms need a head camera", camera_path_,
                             to_string(camera.mounting())));
      builder_ = std::make_unique<AzimuthHistogramBuilder>(std::move(camera), std::move(empty), ctx.param<std::string>("frame") == "body");
    } catch (const CameraModelError& e) {
      ctx.fail(fmt::format("param 'camera': cannot use '{}': {}", camera_path_, e.what()));
    }
    ctx.set_output_lag(clock_.period());
  }

  void process(Context& ctx) override {
    if (const HeadCommand* pan = ctx.get(kHeadPan)) pan_ = pan->pan_deg;
    const Detections* boxes = ctx.get(*boxes_port_);
    if (boxes == nullptr) return;
    const double scale = boxes->image_width > 0
                             ? camera_pixels_per_image_pixel(ctx, fmt::format("the image of input '{}'", boxes_port_->name),
                                                             boxes->image_width, boxes->image_height, builder_->camera(), camera_path_)
                             : 1.0;
    const Timestamp t = ctx.timestamp();
    clock_.start_at(t);
    if (clock_.skips_periods(t)) {  // a gap of more than a period: what can no longer be stamped in order is skipped
      clock_.skip_to(t);
      ctx.warn(
          fmt::format("no image after {} s until {} s: the histograms of the periods ending before {} s are skipped, the one that "
                      "holds the image at {} s too (it could no longer be stamped in order)",
                      format_seconds(last_), format_seconds(t), format_seconds(clock_.end()), format_seconds(last_)));
      builder_->take(pan_);
    }
    last_ = t;
    while (clock_.ended_by(t)) flush(ctx);
    builder_->add_view(pan_);
    for (const Detection& d : boxes->items) {
      const double w = weight_of(d);
      if (w > 0) builder_->add({(d.box.x + 0.5 * d.box.width) * scale - 0.5, (d.box.y + 0.5 * d.box.height) * scale - 0.5}, pan_, w);
    }
  }

  void close(Context& ctx) override {
    if (clock_.started() && PeriodClock::may_emit_partial(ctx)) flush(ctx);
  }

 protected:
  explicit HistogramNode(const Input<Detections>& boxes) : boxes_port_(&boxes) {}
  virtual double weight_of(const Detection& d) const = 0;

 private:
  void flush(Context& ctx) {
    ctx.emit(kHistogram, clock_.end(), builder_->take(pan_));
    clock_.advance();
  }

  const Input<Detections>* boxes_port_;
  std::unique_ptr<AzimuthHistogramBuilder> builder_;
  std::string camera_path_;
  PeriodClock clock_;
  Timestamp last_ = 0;  // of the last image
  double pan_ = 0;
};

}  // namespace percept::vision
