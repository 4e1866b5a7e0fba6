#include "scene/robot_motion.hpp"

#include <cmath>

namespace percept::scene {

RobotCommand command_at(const std::vector<RobotCommand>& schedule, double t) {
  RobotCommand in_force;
  for (const auto& c : schedule) {
    if (c.t > t) break;
    in_force = c;
  }
  return in_force;
}

void RobotMotion::advance(double t, double speed, double turn_rate) {
  const double dt = t - state_.t;
  if (!(dt > 0)) return;
  const double psi = state_.heading;
  if (std::fabs(turn_rate) < 1e-12) {
    state_.x += speed * std::cos(psi) * dt;
    state_.y += speed * std::sin(psi) * dt;
  } else {
    const double r = speed / turn_rate, end = psi + turn_rate * dt;
    state_.x += r * (std::sin(end) - std::sin(psi));
    state_.y -= r * (std::cos(end) - std::cos(psi));
  }
  state_.heading = psi + turn_rate * dt;
  state_.t = t;
}

void RobotMotion::advance(double t, const std::vector<RobotCommand>& schedule) {
  while (state_.t < t) {
    const RobotCommand now = command_at(schedule, state_.t);
    double until = t;
    for (const auto& c : schedule)
      if (c.t > state_.t) {
        until = std::min(until, c.t);
        break;
      }
    advance(until, now.speed, now.turn_rate);
  }
}

}  // namespace percept::scene
