// A real robot head's pan/tilt joint as the actuator nodes see it (conventions.md "Frames and
// angles": pan positive to the left, degrees; a command is an absolute target; stopping means
// holding the current pan). One driver per transport implements it; `head_device` drives one.
//
// Contract for implementations:
//   - The constructor connects and throws DeviceError naming the address when the device is absent
//     or unreachable; it never blocks longer than its timeout.
//   - move_to() returns once the device has accepted the target (not once it has reached it).
//   - hold() stops the joint where it is now and returns the pan/tilt it holds.
//   - position() reads the joint's measured pan/tilt.
//   - Every call throws DeviceError (with the device's own reply when it has one) on failure;
//     a driver is used from one thread at a time.
#pragma once

#include <stdexcept>
#include <string>

namespace percept::actuators {

struct PanTiltTarget {
  double pan_deg = 0.0;   // positive: turned left
  double tilt_deg = 0.0;  // positive: up
  double max_rate_deg_s = 90.0;
  double max_acceleration_deg_s2 = 360.0;
};

struct PanTiltPosition {
  double pan_deg = 0.0;
  double tilt_deg = 0.0;
};

class DeviceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class PanTiltDevice {
 public:
  virtual ~PanTiltDevice() = default;
  virtual void move_to(const PanTiltTarget& target) = 0;
  virtual PanTiltPosition hold() = 0;
  virtual PanTiltPosition position() = 0;
  // Where the device is, for messages ("tcp://127.0.0.1:5600").
  virtual std::string address() const = 0;
};

}  // namespace percept::actuators
