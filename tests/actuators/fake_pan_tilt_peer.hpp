// A fake pan/tilt device on loopback for the driver tests: listens on 127.0.0.1 (an ephemeral
// port), accepts one connection, records every line and answers as README.md's protocol says
// (MOVE → OK, HOLD and POS? → POS <pan> <tilt> with the last target's pan), or stays silent.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace percept::actuators::testing {

class FakePanTiltPeer {
 public:
  explicit FakePanTiltPeer(bool answers = true) : answers_(answers) {
    listener_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    ::bind(listener_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    ::listen(listener_, 1);
    socklen_t len = sizeof a;
    ::getsockname(listener_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { serve(); });
  }
  ~FakePanTiltPeer() {
    done_ = true;
    thread_.join();
    ::close(listener_);
  }

  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  std::vector<std::string> lines() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return lines_;
  }

  // A loopback port with nobody listening (bound, then closed).
  static std::string closed_address() {
    FakePanTiltPeer probe;
    return probe.address();
  }

 private:
  void serve() {
    int fd = -1;
    std::string buffer;
    while (!done_) {
      pollfd p{fd < 0 ? listener_ : fd, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      if (fd < 0) {
        fd = ::accept(listener_, nullptr, nullptr);
        continue;
      }
      char chunk[256];
      const ssize_t n = ::recv(fd, chunk, sizeof chunk, 0);
      if (n <= 0) break;
      buffer.append(chunk, static_cast<std::size_t>(n));
      for (auto end = buffer.find('\n'); end != std::string::npos; end = buffer.find('\n')) {
        const std::string line = buffer.substr(0, end);
        buffer.erase(0, end + 1);
        {
          std::lock_guard<std::mutex> lock(mutex_);
          lines_.push_back(line);
        }
        if (!answers_) continue;
        std::istringstream in(line);
        std::string word;
        in >> word;
        std::string reply = "ERR unknown command\n";
        if (word == "MOVE") {
          in >> pan_;
          reply = "OK\n";
        } else if (word == "HOLD" || word == "POS?") {
          reply = "POS " + std::to_string(pan_) + " 0\n";
        }
        ::send(fd, reply.data(), reply.size(), MSG_NOSIGNAL);
      }
    }
    if (fd >= 0) ::close(fd);
  }

  bool answers_;
  int listener_ = -1;
  int port_ = 0;
  std::atomic<bool> done_{false};
  std::thread thread_;
  mutable std::mutex mutex_;
  std::vector<std::string> lines_;
  double pan_ = 0.0;
};

}  // namespace percept::actuators::testing
