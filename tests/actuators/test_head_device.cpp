// The TCP pan/tilt driver and head_device against a fake device on loopback: the protocol's lines,
// the final HOLD on close (end of stream and a stop request, as SIGINT makes), and errors that name
// the node, the parameter and the address when the device is absent, silent or refuses.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <thread>

#include "fake_pan_tilt_peer.hpp"
#include "percept/harness.hpp"
#include "pipeline_runner.hpp"
#include "tcp_pan_tilt_device.hpp"

namespace percept::actuators {
namespace {

using ::testing::ElementsAre;
using testing::FakePanTiltPeer;
using ::testing::HasSubstr;

TEST(TcpPanTiltDevice, SendsMoveHoldAndPositionLinesAndParsesTheReplies) {
  FakePanTiltPeer peer;
  TcpPanTiltDevice device(peer.address(), std::chrono::milliseconds(1000));
  device.move_to(PanTiltTarget{-12.5, 3.0, 45.0, 200.0});
  const PanTiltPosition held = device.hold();
  EXPECT_DOUBLE_EQ(held.pan_deg, -12.5);
  EXPECT_DOUBLE_EQ(device.position().tilt_deg, 0.0);
  EXPECT_THAT(peer.lines(), ElementsAre("MOVE -12.500 3.000 45.000 200.000", "HOLD", "POS?"));
  EXPECT_EQ(device.address(), "tcp://" + peer.address());
}

TEST(TcpPanTiltDevice, AbsentDeviceIsAnErrorNamingTheAddress) {
  const std::string address = FakePanTiltPeer::closed_address();
  try {
    TcpPanTiltDevice device(address, std::chrono::milliseconds(500));
    FAIL() << "connected to a port nobody listens on";
  } catch (const DeviceError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot reach the pan/tilt device at tcp://" + address));
    EXPECT_THAT(e.what(), HasSubstr("refused"));
  }
  EXPECT_THROW(TcpPanTiltDevice("no-port-here", std::chrono::milliseconds(100)), DeviceError);
  // A port beyond 65535 would reach another one (the resolver takes it modulo 65536).
  try {
    TcpPanTiltDevice device("127.0.0.1:99999", std::chrono::milliseconds(100));
    ADD_FAILURE() << "port 99999 was accepted";
  } catch (const DeviceError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the port '99999' must be a number from 1 to 65535"));
  }
}

TEST(TcpPanTiltDevice, SilentDeviceTimesOutNamingTheCommand) {
  FakePanTiltPeer peer(/*answers=*/false);
  TcpPanTiltDevice device(peer.address(), std::chrono::milliseconds(150));
  try {
    device.move_to(PanTiltTarget{});
    FAIL() << "a device that never answers must time out";
  } catch (const DeviceError& e) {
    EXPECT_THAT(e.what(), HasSubstr("did not answer 'MOVE"));
    EXPECT_THAT(e.what(), HasSubstr("within 150 ms"));
  }
}

TEST(HeadDevice, SendsEveryCommandThenHoldsOnClose) {
  FakePanTiltPeer peer;
  setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1);
  NodeHarness h("head_device", {{"address", peer.address()}});
  h.feed("command", seconds_to_ns(0.1), HeadCommand{10.0, 0.0, 60.0});
  h.feed("command", seconds_to_ns(0.2), HeadCommand{20.0, -5.0, 60.0});
  h.run();
  EXPECT_THAT(peer.lines(), ElementsAre("MOVE 10.000 0.000 60.000 360.000", "MOVE 20.000 -5.000 60.000 360.000", "HOLD"));
}

TEST(HeadDevice, AbsentDeviceFailsBeforeAnythingRunsNamingNodeParameterAndAddress) {
  const std::string address = FakePanTiltPeer::closed_address();
  setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1);
  NodeHarness h("head_device", {{"address", address}, {"timeout", "0.5"}});
  h.feed("command", 0, HeadCommand{});
  try {
    h.run();
    FAIL() << "the run must fail in open()";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("(head_device) failed in open()"));
    EXPECT_THAT(e.what(), HasSubstr("parameter `address`"));
    EXPECT_THAT(e.what(), HasSubstr("tcp://" + address));
  }
}

TEST(HeadDevice, StopRequestStillEndsWithAHold) {
  // A head streaming its pan for an hour into the device; a stop request (what SIGINT sends) ends it.
  FakePanTiltPeer peer;
  const auto out = percept::testing::fresh_temp_dir("device_stop");
  Graph graph = percept::testing::graph_from_yaml(fmt::format(R"(
pipeline: device_stop
nodes:
  head: {{type: sim_head, params: {{duration: 3600, encoder_noise: 0}}}}
  device: {{type: head_device, inputs: {{command: head.pan}}, params: {{address: "{}"}}}}
)",
                                                              peer.address()),
                                                  out);
  Executor executor(graph, ExecutorOptions{});
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    executor.request_stop();
  });
  const RunSummary summary = executor.run();
  stopper.join();
  EXPECT_TRUE(summary.interrupted);
  const auto lines = peer.lines();
  ASSERT_GE(lines.size(), 2u);
  EXPECT_EQ(lines.back(), "HOLD");
  EXPECT_THAT(lines.front(), HasSubstr("MOVE 0.000"));
}

}  // namespace
}  // namespace percept::actuators
