// The robot head's camera in a simulated scene as a live source (issue 6): the frames `percept
// simulate` writes to video.avi for the same scene and seed, rendered one at a time on simulated
// time and emitted as Image packets at their capture times (frame k at k/fps). `pan` turns the head
// on its body (positive to the left): the view turns, the room stays.
//
// Closed loop: `head_pan` is a control input (the node is a source with NodeContract::source()),
// connected as a back-edge from the simulated head joint; each frame is rendered at the latest pan
// the head reported before it. Left unconnected, the head stays at the scene's pan plus `pan`.
#include <fmt/format.h>

#include "head_pan.hpp"
#include "percept/node.hpp"
#include "percept/plugin.hpp"
#include "scene/head_camera.hpp"
#include "scene/scene_parser.hpp"
#include "scene/simulation.hpp"
#include "scene_node_errors.hpp"

namespace percept::sim {

class SimHeadCamera final : public Node {
 public:
  static constexpr Input<HeadCommand> kPan{"head_pan", "the head's current pan (pan_deg, positive to the left), through a back-edge"};
  static constexpr Output<Image> kImage{"image", "the head camera's frames (BGR, 8 bits) at the scene's frame rate"};
  static NodeContract contract() {
    return NodeContract("sim_head_camera", "renders a scene file's head camera on simulated time (as `percept simulate` writes video.avi)")
        .source()
        .input(kPan, HeadCommand{})
        .output(kImage)
        .param(ParamSpec::existing_file("scene", "the scene file (docs/scenes.md); it must have a `camera`"))
        .param(ParamSpec::integer("seed", "random seed of the appearance and sensor noise; -1: the scene's own `seed`")
                   .defaults_to(-1)
                   .at_least(-1))
        .param(ParamSpec::real("pan",
                               "head pan offset, positive to the left, added to the scene's `head.pan`, or with `head_pan` connected to "
                               "that absolute pan (start sim_head's `initial_pan` at the scene's `head.pan`)")
                   .defaults_to(0.0)
                   .range(-180.0, 180.0)
                   .in_unit("deg"))
        .param(ParamSpec::real("duration", "seconds to render; 0: the scene's duration").defaults_to(0.0).at_least(0.0).in_unit("s"));
  }

  void open(Context& ctx) override {
    const std::string path = ctx.param<std::string>("scene");
    open_scene(ctx, path, "rendering", [&] {
      const scene::Scene s = scene::read_scene(path);
      if (!s.visuals.camera)
        ctx.fail(fmt::format("the scene '{}' has no `camera`; add `camera: {{image_size: [640, 480], fps: 30}}`", path));
      const auto seed = ctx.param<std::int64_t>("seed");
      renderer_.emplace(s, seed < 0 ? s.seed : static_cast<std::uint64_t>(seed));
      scene_pan_ = s.head.pan_deg;
      pan_offset_ = ctx.param<double>("pan");
      double duration = ctx.param<double>("duration");
      if (duration <= 0) duration = s.duration ? *s.duration : scene::simulate(s, s.seed).duration;
      frames_ = renderer_->frame_count(duration);
    });
  }

  void process(Context& ctx) override {
    if (next_ >= frames_) return ctx.stop();
    const double pan = reported_pan(ctx, kPan, scene_pan_, first_pan_seen_);
    scene::HeadFrame f = renderer_->render(next_, pan_offset_ + pan);
    const Timestamp t = renderer_->frame_time(next_);
    Image image;
    image.capture_time = t;
    image.camera_id = "head";
    image.pixels = ReadOnlyMat(std::move(f.bgr));
    ctx.emit(kImage, t, std::move(image));
    ++next_;
    ctx.set_progress(static_cast<double>(next_) / static_cast<double>(frames_));
  }

 private:
  std::optional<scene::HeadCameraRenderer> renderer_;
  double scene_pan_ = 0, pan_offset_ = 0;
  bool first_pan_seen_ = false;
  std::int64_t next_ = 0, frames_ = 0;
};

PERCEPT_REGISTER_NODE(SimHeadCamera);

}  // namespace percept::sim
