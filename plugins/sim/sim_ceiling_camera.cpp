// The ceiling camera of a simulated KSERA scene as a live source (issue 6, seed 001): the frames
// `percept simulate` writes to ceiling.avi for the same scene and seed, rendered one at a time on
// simulated time and emitted as Image packets at their capture times (frame k at k/fps), with the
// robot's true pose in the image (conventions.md: pixels, heading ψ = atan2(−Δv, Δu)) at each frame.
//
// Closed loop: `base_velocity` is a control input (the node is a source with NodeContract::source()),
// connected as a back-edge from the robot's controller. Frame k shows the robot moved on from frame
// k − 1 at the latest command stamped before frame k (zero-order hold: a command takes effect at
// its own time, which is the previous frame's when a controller answers each frame). Left
// unconnected, the robot follows the scene's `robot.commands` schedule exactly as `percept simulate`.
#include <fmt/format.h>

#include "percept/messages/actuator_commands.hpp"
#include "percept/messages/pose.hpp"
#include "percept/node.hpp"
#include "percept/plugin.hpp"
#include "scene/ceiling_camera.hpp"
#include "scene/scene_parser.hpp"
#include "scene/simulation.hpp"
#include "scene_node_errors.hpp"

namespace percept::sim {

class SimCeilingCamera final : public Node {
 public:
  static constexpr Input<BaseVelocity> kVelocity{
      "base_velocity", "the robot's commanded velocity (speed m/s on the floor, turn_rate rad/s, positive left), through a back-edge"};
  static constexpr Output<Image> kImage{"image", "the ceiling camera's frames (BGR, 8 bits) at the scene's frame rate"};
  static constexpr Output<Pose2D> kPose{"robot_pose",
                                        "the robot's true pose at each frame: the pixel of the centre of its top, heading in radians"};
  static NodeContract contract() {
    return NodeContract("sim_ceiling_camera",
                        "renders a scene file's ceiling camera on simulated time (as `percept simulate` writes ceiling.avi)")
        .source()
        .input(kVelocity, BaseVelocity{})
        .output(kImage)
        .output(kPose)
        .param(ParamSpec::existing_file("scene", "the scene file (docs/scenes.md); it must have a `ceiling_camera`"))
        .param(ParamSpec::integer("seed", "random seed of the appearance and sensor noise; -1: the scene's own `seed`")
                   .defaults_to(-1)
                   .at_least(-1))
        .param(ParamSpec::real("duration", "seconds to render; 0: the scene's duration").defaults_to(0.0).at_least(0.0).in_unit("s"));
  }

  void open(Context& ctx) override {
    const std::string path = ctx.param<std::string>("scene");
    open_scene(ctx, path, "rendering", [&] {
      const scene::Scene s = scene::read_scene(path);
      if (!s.ceiling)
        ctx.fail(fmt::format(
            "the scene '{}' has no `ceiling_camera`; add `ceiling_camera: {{image_size: [640, 480], fps: 15, height: 2.9}}`", path));
      const auto seed = ctx.param<std::int64_t>("seed");
      renderer_.emplace(s, seed < 0 ? s.seed : static_cast<std::uint64_t>(seed));
      double duration = ctx.param<double>("duration");
      if (duration <= 0) duration = s.duration ? *s.duration : scene::simulate(s, s.seed).duration;
      frames_ = renderer_->frame_count(duration);
      steered_ = ctx.connected(kVelocity.name);
    });
  }

  void process(Context& ctx) override {
    if (next_ >= frames_) return ctx.stop();
    std::optional<scene::RobotCommand> command;
    if (steered_) {
      const BaseVelocity& v = ctx.require(kVelocity);
      command = scene::RobotCommand{0.0, v.speed, v.turn_rate, {}};
    }
    scene::CeilingFrame f = renderer_->render(next_, command);
    const Timestamp t = renderer_->frame_time(next_);
    Image image;
    image.capture_time = t;
    image.camera_id = "ceiling";
    image.pixels = ReadOnlyMat(std::move(f.bgr));
    ctx.emit(kImage, t, std::move(image));
    if (f.robot) {
      const auto p = renderer_->image_pose(*f.robot);
      ctx.emit(kPose, t, Pose2D{p[0], p[1], p[2], "image"});
    }
    ++next_;
    ctx.set_progress(static_cast<double>(next_) / static_cast<double>(frames_));
  }

 private:
  std::optional<scene::CeilingCameraRenderer> renderer_;
  bool steered_ = false;
  std::int64_t next_ = 0, frames_ = 0;
};

PERCEPT_REGISTER_NODE(SimCeilingCamera);

}  // namespace percept::sim
