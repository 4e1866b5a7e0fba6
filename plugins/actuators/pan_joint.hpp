// The simulated pan joint of sim_head (issue 9): first-order dynamics toward the commanded target,
// dφ/dt = (target − φ)/τ, with the speed clamped to the joint's (and the command's) rate limit and
// the pan to its range. Kept apart from the node so that tests compare it with the analytic step
// response φ(t) = target + (φ0 − target)·e^(−t/τ).
#pragma once

#include <algorithm>
#include <cmath>

namespace percept::actuators {

struct PanJointLimits {
  double time_constant_s = 0.2;
  double max_rate_deg_s = 90.0;
  double range_deg = 90.0;  // the pan stays in [−range, range]
};

class PanJoint {
 public:
  PanJoint(PanJointLimits limits, double initial_pan_deg)
      : limits_(limits), pan_(std::clamp(initial_pan_deg, -limits.range_deg, limits.range_deg)) {}

  // Advances by dt seconds toward `target_deg` at no more than `rate_limit_deg_s` (and the joint's own
  // limit). Over one step the exact solution of the linear system is used, so the step size changes
  // nothing while the rate limit is not reached.
  void step(double target_deg, double rate_limit_deg_s, double dt) {
    const double target = std::clamp(target_deg, -limits_.range_deg, limits_.range_deg);
    const double linear = (pan_ - target) * (std::exp(-dt / limits_.time_constant_s) - 1.0);  // Δφ of the unlimited system
    const double max_step = std::min(rate_limit_deg_s, limits_.max_rate_deg_s) * dt;
    pan_ = std::clamp(pan_ + std::clamp(linear, -max_step, max_step), -limits_.range_deg, limits_.range_deg);
  }

  double pan_deg() const { return pan_; }

 private:
  PanJointLimits limits_;
  double pan_;
};

}  // namespace percept::actuators
