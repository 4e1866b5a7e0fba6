// Trains shape_nn's network (seed 001, B2 cue 4: "a neural network trained offline to recognize a
// person's shape") on patches cut from labelled ceiling recordings: positives at every person's
// ground-truth centre (MOTChallenge ids below 100); negatives at random places away from every
// person, beside each person (so that the score peaks on them, not somewhere near them), and at the
// robot (id 100), so that the fixed shape cue does not also score the robot. The network is trained
// and saved when the stream ends (never after a cut-short run). Several recordings: each run stores
// its patches in `samples`; with `accumulate` a run adds to the stored ones and trains on all of them
// (config/ksera/README.md runs it over a data set's train/).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include "cue_node.hpp"
#include "particle_filter.hpp"
#include "percept/plugin.hpp"
#include "shape_network.hpp"

namespace percept::tracking {

class ShapeNnTrainer final : public Node {
 public:
  static constexpr Input<Image> kImage{"image", "the frames (BGR, 8 bits)"};
  static constexpr Input<Tracks> kTruth{"truth", "ground truth of the same frames (mot_source of gt.txt)"};
  static NodeContract contract() {
    return NodeContract("shape_nn_trainer",
                        "trains shape_nn's person-from-above network on patches at the ground truth; saves it at the end")
        .input(kImage)
        .input(kTruth)
        .param(ParamSpec::path("path", "the network file to write (OpenCV YAML/XML)"))
        .param(
            ParamSpec::integer("patch", "side of the square patch, as shape_nn will use it").defaults_to(80).range(8, 4096).in_unit("px"))
        .param(nadir_camera_param())
        .param(ParamSpec::integer("hidden", "hidden units").defaults_to(32).at_least(1))
        .param(ParamSpec::integer("iterations", "training iterations (RPROP)").defaults_to(300).at_least(1))
        .param(ParamSpec::integer("every", "use every n-th frame (neighbouring frames are nearly the same)").defaults_to(5).at_least(1))
        .param(ParamSpec::integer("negatives", "random negative patches per used frame").defaults_to(6).at_least(0))
        .param(ParamSpec::integer("near_negatives", "negative patches per person and used frame, 0.6-1.5 patch sides from them")
                   .defaults_to(4)
                   .at_least(0))
        .param(ParamSpec::integer("seed", "random seed of the negative positions").defaults_to(3).at_least(0))
        .param(ParamSpec::path("samples", "where the patches are stored for later runs; empty: not stored").defaults_to(""))
        .param(ParamSpec::boolean("accumulate", "add to the patches already in `samples` and train on all").defaults_to(false));
  }
  void open(Context& ctx) override {
    patch_ = static_cast<int>(ctx.param<std::int64_t>("patch"));
    nadir_ = nadir_of_camera(ctx);
    rng_.seed(static_cast<std::uint64_t>(ctx.param<std::int64_t>("seed")));
  }
  void process(Context& ctx) override {
    const Tracks* truth = ctx.get(kTruth);
    if (!truth || !ctx.get(kImage) || frame_++ % ctx.param<std::int64_t>("every") != 0) return;
    const cv::Mat& frame = bgr_of(ctx, kImage);
    check_patch_fits(ctx, patch_, frame.size());  // a patch larger than the frame is a mistake, not a border
    std::vector<cv::Point2d> centres, people;
    for (const Track& t : truth->items) {
      const cv::Point2d c(t.box.x + t.box.width / 2, t.box.y + t.box.height / 2);
      if (t.id < 100) people.push_back(c);
      centres.push_back(c);
      labels_.push_back(t.id < 100 ? 1.0f : 0.0f);
    }
    const auto negative = [&](cv::Point2d c) {
      for (const auto& p : people)
        if (std::hypot(p.x - c.x, p.y - c.y) < patch_ / 2.0) return;  // that patch shows a person
      centres.push_back(c);
      labels_.push_back(0.0f);
    };
    std::uniform_real_distribution<double> u(0, frame.cols - 1.0), v(0, frame.rows - 1.0);
    for (std::int64_t n = 0; n < ctx.param<std::int64_t>("negatives"); ++n) negative({u(rng_), v(rng_)});
    std::uniform_real_distribution<double> direction(0, 2 * CV_PI), distance(0.6 * patch_, 1.5 * patch_);
    for (const auto& p : people)
      for (std::int64_t n = 0; n < ctx.param<std::int64_t>("near_negatives"); ++n) {
        const double a = direction(rng_), d = distance(rng_);
        negative({std::clamp(p.x + d * std::cos(a), 0.0, frame.cols - 1.0), std::clamp(p.y + d * std::sin(a), 0.0, frame.rows - 1.0)});
      }
    features_.push_back(shape_features(prepare_for_shapes(frame, patch_), centres, patch_, nadir_or_centre(nadir_, frame)));
  }
  void close(Context& ctx) override {
    if (ctx.close_reason() != CloseReason::kEndOfStream) return;
    if (features_.rows == 0)
      ctx.fail("no labelled frames arrived: connect `truth` to a mot_source of the recording's gt.txt at the video's fps");
    if (const std::string samples = ctx.param<std::string>("samples"); !samples.empty()) {
      if (ctx.param<bool>("accumulate") && std::filesystem::exists(samples)) add_stored(ctx, samples);
      cv::FileStorage out(samples, cv::FileStorage::WRITE);
      out << "features" << features_ << "labels" << cv::Mat(labels_, true);
    }
    const auto net = train_shape_network(features_, labels_, static_cast<int>(ctx.param<std::int64_t>("hidden")),
                                         static_cast<int>(ctx.param<std::int64_t>("iterations")));
    const std::filesystem::path path = ctx.param<std::string>("path");
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    net->save(path.string());
  }

 private:
  void add_stored(const Context& ctx, const std::string& samples) {
    cv::FileStorage in(samples, cv::FileStorage::READ);
    cv::Mat features, labels;
    if (in.isOpened()) {
      in["features"] >> features;
      in["labels"] >> labels;
    }
    if (features.cols != features_.cols || labels.rows != features.rows)
      ctx.fail(
          fmt::format("'{}' (parameter 'samples') holds {} patches of {} values, this run makes {} values per patch: written by another "
                      "version of shape_nn_trainer? start again with accumulate: false",
                      samples, features.rows, features.cols, features_.cols));
    cv::vconcat(features, features_, features_);
    std::vector<float> all(labels.begin<float>(), labels.end<float>());
    all.insert(all.end(), labels_.begin(), labels_.end());
    labels_ = std::move(all);
  }

  int patch_ = 0;
  std::optional<cv::Point2d> nadir_;
  std::int64_t frame_ = 0;
  ParticleRng rng_;
  cv::Mat features_;
  std::vector<float> labels_;
};

PERCEPT_REGISTER_NODE(ShapeNnTrainer);

}  // namespace percept::tracking
