// The head controller's motion profile (issue 9): a setpoint that moves toward a goal with its speed
// limited to `max_rate` and its change of speed to `max_acceleration` (a trapezoidal profile, the
// speed also limited to what can still be braked to a stop at the goal, so it never overshoots it),
// in discrete steps of dt: every step's speed and change of speed respect the limits exactly.
#pragma once

#include <algorithm>
#include <cmath>

namespace percept::actuators {

class SetpointProfile {
 public:
  SetpointProfile(double max_rate_deg_s, double max_acceleration_deg_s2)
      : max_rate_(max_rate_deg_s), max_acceleration_(max_acceleration_deg_s2) {}

  void reset(double position_deg) {
    position_ = position_deg;
    velocity_ = 0.0;
  }

  // Advances by dt toward `goal_deg`: the speed is the largest one (within the limits) from which
  // the setpoint can still stop at the goal, decelerating by at most max_acceleration·dt a step.
  void step(double goal_deg, double dt) {
    const double error = goal_deg - position_, distance = std::fabs(error), direction = error < 0 ? -1.0 : 1.0;
    const double dv = max_acceleration_ * dt;
    // Distance covered over the steps v, v − dv, v − 2dv, ... > 0 (this step included).
    auto stopping_distance = [&](double v) {
      const double k = std::ceil(v / dv - 1e-12);
      return dt * (k * v - dv * k * (k - 1.0) / 2.0);
    };
    double lo = 0.0, hi = max_rate_;
    if (stopping_distance(hi) > distance)
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (stopping_distance(mid) <= distance ? lo : hi) = mid;
      }
    else
      lo = hi;
    const double wanted = direction * lo;
    velocity_ += std::clamp(wanted - velocity_, -dv, dv);
    position_ += velocity_ * dt;
    if (std::fabs(goal_deg - position_) < 1e-9 && std::fabs(velocity_) <= dv) {
      position_ = goal_deg;
      velocity_ = 0.0;
    }
  }

  double position_deg() const { return position_; }
  double velocity_deg_s() const { return velocity_; }

 private:
  double max_rate_, max_acceleration_;
  double position_ = 0.0, velocity_ = 0.0;
};

}  // namespace percept::actuators
