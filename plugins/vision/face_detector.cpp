// The face-detector baseline of the speaker localizer: OpenCV's Viola-Jones cascade on every frame it
// receives (face_detection.hpp). A missing or invalid cascade file is an error at open, never an empty result.
// With `regions` connected (beyond the seed) it searches only around those boxes, e.g. the strongest
// proto-objects: attention picks where to look, the cascade checks, at a fraction of the cost.
#include <fmt/format.h>

#include <memory>
#include <vector>

#include "face_detection.hpp"
#include "image_checks.hpp"
#include "percept/plugin.hpp"

namespace percept::vision {

class FaceDetector final : public Node {
 public:
  static constexpr Input<Image> kImage{"image", "frames (BGR or grey)"};
  static constexpr Input<Detections> kRegions{"regions", "optional: search only around these boxes (each grown by region_margin)"};
  static constexpr Output<Detections> kFaces{"faces", "face boxes, score = merged neighbours, label `face`"};
  static NodeContract contract() {
    return NodeContract("face_detector", "finds faces with an OpenCV cascade classifier (Viola-Jones)")
        .input(kImage)
        .optional_input(kRegions)
        .output(kFaces)
        .param(ParamSpec::existing_file("cascade", "the cascade XML file")
                   .defaults_to("/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml"))
        .param(ParamSpec::real("scale_factor", "scale step between detection windows").defaults_to(1.1).range(1.01, 2.0))
        .param(ParamSpec::integer("min_neighbors", "raw detections a face needs").defaults_to(4).range(0, 100))
        .param(ParamSpec::integer("min_size", "smallest face, at the detection resolution").defaults_to(24).range(8, 4096).in_unit("px"))
        .param(ParamSpec::integer("detect_width", "reduce wider frames to this width first; 0: full resolution")
                   .defaults_to(0)
                   .range(0, 8192)
                   .in_unit("px"))
        .param(ParamSpec::real("region_margin", "with regions: each box grown on every side by this share of its longer side")
                   .defaults_to(0.5)
                   .range(0, 10));
  }

  void open(Context& ctx) override {
    FaceDetectorParams p{ctx.param<double>("scale_factor"), ctx.param<int>("min_neighbors"), ctx.param<int>("min_size"),
                         ctx.param<int>("detect_width")};
    region_margin_ = ctx.param<double>("region_margin");
    gated_ = ctx.connected(kRegions.name);
    try {
      detection_ = std::make_unique<FaceDetection>(ctx.param<std::string>("cascade"), p);
    } catch (const std::runtime_error& e) {
      ctx.fail(fmt::format("param 'cascade': {}", e.what()));
    }
  }

  void process(Context& ctx) override {
    const Image* image = ctx.get(kImage);
    if (image == nullptr) return;  // regions of a frame this node does not see (a throttle before `image`)
    check_image(ctx, *image, kImage.name, false);
    const cv::Mat& pixels = image->pixels.view();
    Detections out{{}, pixels.cols, pixels.rows};
    for (const Face& f : gated_ ? detection_->detect_in(pixels, search_regions(ctx, pixels.size())) : detection_->detect(pixels))
      out.items.push_back({{f.box.x, f.box.y, f.box.width, f.box.height}, static_cast<double>(f.neighbours), "face"});
    ctx.emit(kFaces, ctx.timestamp(), std::move(out));
  }

 private:
  // An empty regions packet means attention found nothing, and nothing is searched. No packet at the
  // frame's timestamp means the two streams are not stamped alike (another video, another sync
  // policy): the frame is not searched either, but that deserves a word.
  std::vector<cv::Rect> search_regions(Context& ctx, cv::Size frame) {
    std::vector<cv::Rect> out;
    const Detections* regions = ctx.get(kRegions);
    if (regions == nullptr) {
      if (!warned_)
        ctx.warn(
            fmt::format("frame at t = {} s has no `regions` packet at its timestamp and is not searched; are `image` and "
                        "`regions` stamped by the same frames?",
                        format_seconds(ctx.timestamp())));
      warned_ = true;
      return out;
    }
    for (const Detection& d : regions->items)
      out.push_back(search_region({d.box.x, d.box.y, d.box.width, d.box.height}, region_margin_, frame));
    return out;
  }

  std::unique_ptr<FaceDetection> detection_;
  double region_margin_ = 0.5;
  bool gated_ = false, warned_ = false;
};

PERCEPT_REGISTER_NODE(FaceDetector);

}  // namespace percept::vision
