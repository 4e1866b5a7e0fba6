// A pan/tilt head on the network speaking the line protocol of README.md ("The pan/tilt line
// protocol"): one ASCII command per line over TCP, one reply line per command.
//
//   MOVE <pan_deg> <tilt_deg> <max_rate_deg_s> <max_acceleration_deg_s2>   ->  OK
//   HOLD                                                                   ->  POS <pan_deg> <tilt_deg>
//   POS?                                                                   ->  POS <pan_deg> <tilt_deg>
//   any failure                                                            ->  ERR <text>
#pragma once

#include <chrono>
#include <string>

#include "pan_tilt_device.hpp"

namespace percept::actuators {

class TcpPanTiltDevice final : public PanTiltDevice {
 public:
  // `address` is "host:port" (a numeric IPv4 address or a host name). Connects within `timeout`
  // (which also bounds every reply), or throws DeviceError naming the address and the reason.
  TcpPanTiltDevice(const std::string& address, std::chrono::milliseconds timeout);
  ~TcpPanTiltDevice() override;
  TcpPanTiltDevice(const TcpPanTiltDevice&) = delete;
  TcpPanTiltDevice& operator=(const TcpPanTiltDevice&) = delete;

  void move_to(const PanTiltTarget& target) override;
  PanTiltPosition hold() override;
  PanTiltPosition position() override;
  std::string address() const override { return "tcp://" + address_; }

 private:
  std::string request(const std::string& line);  // sends one line, returns the reply line
  PanTiltPosition parse_position(const std::string& command, const std::string& reply) const;

  std::string address_;
  std::chrono::milliseconds timeout_;
  int fd_ = -1;
  std::string buffer_;  // received bytes after the last complete line
};

}  // namespace percept::actuators
