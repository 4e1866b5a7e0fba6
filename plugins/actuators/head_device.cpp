// Drives a real pan/tilt head (pan_tilt_device.hpp) from HeadCommand packets: each command becomes
// one MOVE to its absolute target at its rate limit. When the node closes (end of stream, a failure
// elsewhere, or SIGINT, which makes the executor close every node) it sends HOLD, so the head stops
// where it is (conventions.md: stopping means holding the current pan). An absent device fails the
// run in open(), before anything moves, naming the parameter and the address.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "percept/node.hpp"
#include "percept/plugin.hpp"
#include "tcp_pan_tilt_device.hpp"

namespace percept::actuators {

class HeadDevice final : public Node {
 public:
  static constexpr Input<HeadCommand> kCommand{"command", "absolute pan/tilt targets with their rate limit"};
  static NodeContract contract() {
    return NodeContract("head_device", "sends head commands to a pan/tilt device over TCP (README: the line protocol); holds on close")
        .input(kCommand)
        .param(ParamSpec::text("address", "the device, host:port (e.g. 127.0.0.1:5600)"))
        .param(ParamSpec::real("timeout", "to connect and for each reply").defaults_to(1.0).range(0.01, 60.0).in_unit("s"))
        .param(ParamSpec::real("max_acceleration", "acceleration limit sent with every target")
                   .defaults_to(360.0)
                   .range(1.0, 10000.0)
                   .in_unit("deg/s^2"));
  }

  void open(Context& ctx) override {
    const std::string address = ctx.param<std::string>("address");
    max_acceleration_ = ctx.param<double>("max_acceleration");
    const auto timeout = std::chrono::milliseconds(static_cast<long long>(std::lround(1000.0 * ctx.param<double>("timeout"))));
    try {
      device_ = std::make_unique<TcpPanTiltDevice>(address, timeout);
    } catch (const DeviceError& e) {
      ctx.fail(fmt::format("{} (parameter `address` = '{}'); is the head powered and on the network?", e.what(), address));
    }
  }

  void process(Context& ctx) override {
    const HeadCommand& c = ctx.require(kCommand);
    try {
      device_->move_to(PanTiltTarget{c.pan_deg, c.tilt_deg, c.max_rate_deg_s, max_acceleration_});
    } catch (const DeviceError& e) {
      ctx.fail(fmt::format("at t = {} s: {}", format_seconds(ctx.timestamp()), e.what()));
    }
  }

  void close(Context& ctx) override {
    if (!device_) return;
    try {
      device_->hold();
    } catch (const DeviceError& e) {
      // The run is ending anyway; say so rather than hiding that the head may still be moving.
      ctx.warn(fmt::format("the final HOLD failed: {}", e.what()));
    }
  }

 private:
  std::unique_ptr<PanTiltDevice> device_;
  double max_acceleration_ = 360.0;
};

PERCEPT_REGISTER_NODE(HeadDevice);

}  // namespace percept::actuators
