#include "tcp_pan_tilt_device.hpp"

#include <fmt/format.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>

namespace percept::actuators {

namespace {

// Waits until `fd` is ready for `events` or the deadline passes; false on timeout.
bool wait_for(int fd, short events, std::chrono::steady_clock::time_point deadline) {
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) return false;
    pollfd p{fd, events, 0};
    const int r = ::poll(&p, 1, static_cast<int>(left));
    if (r > 0) return true;
    if (r == 0) return false;
    if (errno != EINTR) return false;
  }
}

}  // namespace

TcpPanTiltDevice::TcpPanTiltDevice(const std::string& address, std::chrono::milliseconds timeout) : address_(address), timeout_(timeout) {
  const auto colon = address.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == address.size())
    throw DeviceError(fmt::format("'{}' is not a device address; write host:port, e.g. 127.0.0.1:5600", address));
  const std::string host = address.substr(0, colon), port = address.substr(colon + 1);
  // getaddrinfo takes a port beyond 65535 modulo 65536: another device's port, without a word.
  if (port.find_first_not_of("0123456789") != std::string::npos || port.size() > 5 || std::stoi(port) < 1 || std::stoi(port) > 65535)
    throw DeviceError(fmt::format("'{}' is not a device address: the port '{}' must be a number from 1 to 65535", address, port));
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (const int rc = ::getaddrinfo(host.c_str(), port.c_str(), &hints, &found); rc != 0)
    throw DeviceError(fmt::format("cannot resolve the pan/tilt device at tcp://{}: {}", address, ::gai_strerror(rc)));
  std::string reason = "no address";
  const auto deadline = std::chrono::steady_clock::now() + timeout_;
  for (addrinfo* a = found; a != nullptr && fd_ < 0; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) {
      reason = std::strerror(errno);
      continue;
    }
    int rc = ::connect(fd, a->ai_addr, a->ai_addrlen);
    if (rc != 0 && errno == EINPROGRESS) {
      if (!wait_for(fd, POLLOUT, deadline)) {
        reason = fmt::format("no answer within {} ms", timeout_.count());
        ::close(fd);
        continue;
      }
      int err = 0;
      socklen_t len = sizeof err;
      ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
      rc = err == 0 ? 0 : -1;
      errno = err;
    }
    if (rc != 0) {
      reason = std::strerror(errno);
      ::close(fd);
      continue;
    }
    fd_ = fd;
  }
  ::freeaddrinfo(found);
  if (fd_ < 0) throw DeviceError(fmt::format("cannot reach the pan/tilt device at tcp://{}: {}", address, reason));
}

TcpPanTiltDevice::~TcpPanTiltDevice() {
  if (fd_ >= 0) ::close(fd_);
}

std::string TcpPanTiltDevice::request(const std::string& line) {
  const auto deadline = std::chrono::steady_clock::now() + timeout_;
  const std::string out = line + "\n";
  for (std::size_t sent = 0; sent < out.size();) {
    if (!wait_for(fd_, POLLOUT, deadline))
      throw DeviceError(fmt::format("the pan/tilt device at tcp://{} took no command within {} ms", address_, timeout_.count()));
    const ssize_t n = ::send(fd_, out.data() + sent, out.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
    if (n < 0)
      throw DeviceError(fmt::format("sending '{}' to the pan/tilt device at tcp://{} failed: {}", line, address_, std::strerror(errno)));
    sent += static_cast<std::size_t>(n);
  }
  while (true) {
    if (const auto end = buffer_.find('\n'); end != std::string::npos) {
      std::string reply = buffer_.substr(0, end);
      buffer_.erase(0, end + 1);
      if (!reply.empty() && reply.back() == '\r') reply.pop_back();
      if (reply.rfind("ERR", 0) == 0)
        throw DeviceError(fmt::format("the pan/tilt device at tcp://{} refused '{}': {}", address_, line, reply));
      return reply;
    }
    if (!wait_for(fd_, POLLIN, deadline))
      throw DeviceError(fmt::format("the pan/tilt device at tcp://{} did not answer '{}' within {} ms", address_, line, timeout_.count()));
    char chunk[256];
    const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
    if (n == 0) throw DeviceError(fmt::format("the pan/tilt device at tcp://{} closed the connection after '{}'", address_, line));
    if (n < 0) throw DeviceError(fmt::format("reading from the pan/tilt device at tcp://{} failed: {}", address_, std::strerror(errno)));
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

PanTiltPosition TcpPanTiltDevice::parse_position(const std::string& command, const std::string& reply) const {
  std::istringstream in(reply);
  std::string word;
  PanTiltPosition p;
  if (!(in >> word >> p.pan_deg >> p.tilt_deg) || word != "POS" || !std::isfinite(p.pan_deg) || !std::isfinite(p.tilt_deg))
    throw DeviceError(
        fmt::format("the pan/tilt device at tcp://{} answered '{}' to '{}', expected 'POS <pan> <tilt>'", address_, reply, command));
  return p;
}

void TcpPanTiltDevice::move_to(const PanTiltTarget& t) {
  const std::string line =
      fmt::format("MOVE {:.3f} {:.3f} {:.3f} {:.3f}", t.pan_deg, t.tilt_deg, t.max_rate_deg_s, t.max_acceleration_deg_s2);
  const std::string reply = request(line);
  if (reply != "OK")
    throw DeviceError(fmt::format("the pan/tilt device at tcp://{} answered '{}' to '{}', expected 'OK'", address_, reply, line));
}

PanTiltPosition TcpPanTiltDevice::hold() { return parse_position("HOLD", request("HOLD")); }

PanTiltPosition TcpPanTiltDevice::position() { return parse_position("POS?", request("POS?")); }

}  // namespace percept::actuators
