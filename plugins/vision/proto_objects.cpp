// Proto-objects (algorithms.md §A4; seed 000 §4.2): each frame is segmented into salient regions
// (saliency.hpp: skin colour weighted most, then colour contrast, intensity contrast and motion), and
// the regions weaker than the scene's mean saliency are dropped. That mean is measured over the first
// `calibration` seconds: the mean saliency of the proto-objects found in those frames (the mean of
// the saliency map when there were none). The calibration frames are held back until it is known,
// then filtered like every later frame, so the output is stamped up to twice `calibration` late.
// Of the regions above the threshold, a frame yields its `max_objects` most salient ones: attention's
// winner-take-all (Walther & Koch 2006). Every region above the threshold voting with its saliency
// lets the many regions of a textured background outvote one face (README.md, "Proto-objects").
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>

#include "image_checks.hpp"
#include "percept/plugin.hpp"
#include "saliency.hpp"

namespace percept::vision {

class ProtoObjects final : public Node {
 public:
  static constexpr Input<Image> kImage{"image", "BGR frames"};
  static constexpr Output<Detections> kObjects{"objects", "proto-objects above the threshold: box, score = saliency (0–255)"};
  static NodeContract contract() {
    return NodeContract("proto_objects", "segments frames into salient proto-objects (skin, colour, intensity, motion)")
        .input(kImage)
        .output(kObjects)
        .param(ParamSpec::real("skin_weight", "weight of the skin-colour likelihood").defaults_to(3.0).at_least(0))
        .param(ParamSpec::real("colour_weight", "weight of the chroma contrast").defaults_to(1.0).at_least(0))
        .param(ParamSpec::real("intensity_weight", "weight of the luma contrast").defaults_to(1.0).at_least(0))
        .param(ParamSpec::real("motion_weight", "weight of the frame difference").defaults_to(1.0).at_least(0))
        .param(ParamSpec::real("calibration", "the first seconds whose mean saliency is the threshold; 0: no threshold")
                   .defaults_to(0.5)
                   .at_least(0)
                   .in_unit("s"))
        .param(ParamSpec::real("segment_level", "saliency a pixel needs to belong to a region").defaults_to(32).range(1, 255))
        .param(ParamSpec::real("min_area", "smallest region kept").defaults_to(400).at_least(0).in_unit("px"))
        .param(ParamSpec::integer("work_width", "frames are reduced to this width first").defaults_to(160).range(16, 4096).in_unit("px"))
        .param(ParamSpec::real("max_aspect", "boxes more elongated than this lose saliency in proportion").defaults_to(2.0).at_least(1))
        .param(ParamSpec::real("max_width_ratio", "boxes wider than this times their height lose saliency in proportion; 0: not")
                   .defaults_to(1.1)
                   .at_least(0))
        .param(ParamSpec::integer("max_objects", "the most salient regions above the threshold a frame yields; 0: all of them")
                   .defaults_to(1)
                   .at_least(0))
        .param(ParamSpec::boolean("white_balance", "shades-of-grey white balance before the skin model").defaults_to(true));
  }

  void open(Context& ctx) override {
    SaliencyParams p;
    p.weights = {ctx.param<double>("skin_weight"), ctx.param<double>("colour_weight"), ctx.param<double>("intensity_weight"),
                 ctx.param<double>("motion_weight")};
    if (p.weights.skin + p.weights.colour + p.weights.intensity + p.weights.motion <= 0) ctx.fail("at least one weight must be positive");
    p.segment_level = ctx.param<double>("segment_level");
    p.min_area = ctx.param<double>("min_area");
    p.work_width = ctx.param<int>("work_width");
    p.max_aspect = ctx.param<double>("max_aspect");
    p.max_width_ratio = ctx.param<double>("max_width_ratio");
    if (p.max_width_ratio == 0) p.max_width_ratio = INFINITY;
    p.skin.white_balance = ctx.param<bool>("white_balance");
    segmenter_ = ProtoObjectSegmenter(p);
    max_objects_ = static_cast<std::size_t>(ctx.param<int>("max_objects"));
    calibration_ = seconds_to_ns(ctx.param<double>("calibration"));
    calibrated_ = calibration_ == 0;
    // Held frames are released by the first frame at or after the calibration's end, which can lie up
    // to one frame gap beyond it (container timestamps are rounded to milliseconds): the lag allows
    // any gap shorter than the calibration itself.
    ctx.set_output_lag(2 * calibration_);
  }

  void process(Context& ctx) override {
    const Image& image = ctx.require(kImage);
    check_image(ctx, image, kImage.name, true);
    Frame frame{ctx.timestamp(), {image.pixels.cols(), image.pixels.rows()}, segmenter_.segment(image.pixels.input())};
    if (calibrated_) return emit(ctx, std::move(frame));
    if (held_.empty()) calibration_end_ = ctx.timestamp() + calibration_;
    if (!held_.empty() && ctx.timestamp() - held_.front().t > 2 * calibration_)
      ctx.fail(
          fmt::format("the frame at {} s comes {} s after the first one, but parameter 'calibration' ({} s) holds frames for at most "
                      "2 × calibration: expected calibration of at least {} s for a source this slow (0: no threshold)",
                      format_seconds(ctx.timestamp()), format_seconds(ctx.timestamp() - held_.front().t), format_seconds(calibration_),
                      format_seconds((ctx.timestamp() - held_.front().t + 1) / 2)));
    if (ctx.timestamp() >= calibration_end_) {
      calibrate(ctx);
      return emit(ctx, std::move(frame));
    }
    held_.push_back(std::move(frame));
    map_sum_ += cv::mean(segmenter_.saliency_map())[0];
  }

  void close(Context& ctx) override {
    if (!calibrated_ && !held_.empty() && ctx.close_reason() == CloseReason::kEndOfStream) calibrate(ctx);
  }

 private:
  struct Frame {
    Timestamp t;
    cv::Size size;
    std::vector<ProtoObject> objects;
  };

  void calibrate(Context& ctx) {
    double sum = 0;
    std::size_t n = 0;
    for (const Frame& f : held_)
      for (const ProtoObject& o : f.objects) sum += o.saliency, ++n;
    threshold_ = n > 0 ? sum / static_cast<double>(n) : map_sum_ / static_cast<double>(std::max<std::size_t>(1, held_.size()));
    calibrated_ = true;
    for (Frame& f : held_) emit(ctx, std::move(f));
    held_.clear();
  }
  void emit(Context& ctx, Frame frame) {
    std::vector<ProtoObject>& objects = frame.objects;
    std::erase_if(objects, [&](const ProtoObject& o) { return o.saliency < threshold_; });
    // Stable: regions of equal saliency keep the segmenter's (raster) order, so runs are reproducible.
    std::stable_sort(objects.begin(), objects.end(), [](const ProtoObject& a, const ProtoObject& b) { return a.saliency > b.saliency; });
    if (max_objects_ > 0 && objects.size() > max_objects_) objects.resize(max_objects_);
    Detections out{{}, frame.size.width, frame.size.height};
    for (const ProtoObject& o : objects) out.items.push_back({{o.box.x, o.box.y, o.box.width, o.box.height}, o.saliency, "proto_object"});
    ctx.emit(kObjects, frame.t, std::move(out));
  }

  ProtoObjectSegmenter segmenter_;
  Timestamp calibration_ = 0, calibration_end_ = 0;
  bool calibrated_ = false;
  double threshold_ = 0, map_sum_ = 0;
  std::size_t max_objects_ = 1;
  std::deque<Frame> held_;
};

PERCEPT_REGISTER_NODE(ProtoObjects);

}  // namespace percept::vision
