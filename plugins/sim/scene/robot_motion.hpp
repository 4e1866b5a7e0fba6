// The robot's motion on the floor under velocity commands (conventions.md "Frames and angles"): a
// unicycle with forward speed s (m/s) and turn rate ω (rad/s, positive turns left), heading ψ from
// +x counter-clockwise. Over an interval of constant command it follows the exact arc
//   x(t) = x0 + (s/ω)·(sin(ψ0 + ωt) − sin ψ0),  y(t) = y0 − (s/ω)·(cos(ψ0 + ωt) − cos ψ0),  ψ = ψ0 + ωt
// (a straight line when ω = 0), the limit of conventions.md's update u += s·cos ψ·dt, v −= s·sin ψ·dt,
// ψ += ω·dt as dt → 0, so the path does not depend on the frame rate it is sampled at.
#pragma once

#include <vector>

#include "scene/ceiling.hpp"

namespace percept::scene {

struct RobotState {
  double t = 0;         // s
  double x = 0, y = 0;  // floor, m
  double heading = 0;   // rad, unwrapped (it keeps counting past ±π)
};

// The schedule's command in force at `t`: the last one with t_i <= t; standing still before the first.
RobotCommand command_at(const std::vector<RobotCommand>& schedule, double t);

class RobotMotion {
 public:
  explicit RobotMotion(RobotState start) : state_(start) {}

  // Moves on at a constant command until `t` (no-op when t is not later than the state's time).
  void advance(double t, double speed, double turn_rate);
  // Follows `schedule` until `t`, switching commands exactly at their times.
  void advance(double t, const std::vector<RobotCommand>& schedule);

  const RobotState& state() const { return state_; }

 private:
  RobotState state_;
};

}  // namespace percept::scene
