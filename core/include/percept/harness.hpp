// A test harness for one node (like MediaPipe's CalculatorRunner or GstHarness): feed packets to
// named inputs, run the node through the real executor, collect what it emits on each output.
//
//   NodeHarness h("throttle", {{"period", "0.5"}});
//   for (int i = 0; i < 10; ++i) h.feed("in", seconds_to_ns(0.1 * i), Flag{true});
//   h.run();
//   EXPECT_EQ(h.outputs("out").size(), 2u);
//
// Parameters are given as YAML scalar texts (a list as "[1, 2]") and validated exactly as in a
// pipeline file, when run() builds the graph: a bad value throws InvalidPipeline from run() (with the
// message `percept validate` would print), a failure inside the node RunError.
//   EXPECT_THROW(NodeHarness("throttle", {{"period", "0"}}).run(), InvalidPipeline);
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "percept/plugin.hpp"
#include "percept/runtime/executor.hpp"

namespace percept {

class NodeHarness {
 public:
  // The node type `type`, found on the plugin path.
  explicit NodeHarness(const std::string& type, std::map<std::string, std::string> params = {});
  // A node compiled into the test itself.
  explicit NodeHarness(NodeFactory factory, std::map<std::string, std::string> params = {});
  ~NodeHarness();
  NodeHarness(NodeHarness&&) noexcept;
  NodeHarness& operator=(NodeHarness&&) noexcept;

  NodeHarness& sync(const SyncSpec& spec);
  // Marks an input as fed through a back-edge (it sees the latest packet strictly before each set).
  NodeHarness& back_edge(const std::string& input);

  void feed(const std::string& input, Packet packet);
  template <class T>
  void feed(const std::string& input, Timestamp t, T value) {
    feed(input, Packet::make<T>(t, std::move(value)));
  }

  // Opens the node, delivers every fed packet, ends every input, closes the node.
  RunSummary run(int threads = 1);

  const std::vector<Packet>& outputs(const std::string& port) const;
  template <class T>
  std::vector<T> values(const std::string& port) const {
    std::vector<T> out;
    for (const auto& p : outputs(port)) out.push_back(p.get<T>());
    return out;
  }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace percept
