#include "percept/harness.hpp"

#include <fmt/format.h>

#include <set>

#include "percept/runtime/registry.hpp"

namespace percept {

namespace {

// Emits the packets fed to one input of the node under test, then ends.
class Feeder final : public Node {
 public:
  explicit Feeder(const std::vector<Packet>* packets) : packets_(packets) {}
  void process(Context& ctx) override {
    if (next_ >= packets_->size()) {
      ctx.stop();
      return;
    }
    ctx.emit("out", (*packets_)[next_++]);
  }

 private:
  const std::vector<Packet>* packets_;
  std::size_t next_ = 0;
};

// Keeps every packet of one output of the node under test.
class Collector final : public Node {
 public:
  explicit Collector(std::vector<Packet>* out) : out_(out) {}
  void process(Context& ctx) override { out_->push_back(ctx.input("in")); }

 private:
  std::vector<Packet>* out_;
};

}  // namespace

struct NodeHarness::Impl {
  NodeFactory factory;
  std::map<std::string, std::string> params;
  std::optional<SyncSpec> sync;
  std::set<std::string> back_edges;
  std::map<std::string, std::vector<Packet>> fed;
  std::map<std::string, std::vector<Packet>> collected;
  std::unique_ptr<Registry> registry;
};

NodeHarness::NodeHarness(const std::string& type, std::map<std::string, std::string> params) {
  const RegisteredNode* reg = Registry::global().find(type);
  if (reg == nullptr) {
    const std::string hint = did_you_mean(type, Registry::global().node_types());
    throw std::invalid_argument(fmt::format("node type '{}' is not on the plugin path{}; {}", type, hint.empty() ? "" : " (" + hint + ")",
                                            Registry::global().unknown_type_fix()));
  }
  impl_ = std::make_unique<Impl>(Impl{*reg->factory, std::move(params), {}, {}, {}, {}, {}});
}

NodeHarness::NodeHarness(NodeFactory factory, std::map<std::string, std::string> params)
    : impl_(std::make_unique<Impl>(Impl{std::move(factory), std::move(params), {}, {}, {}, {}, {}})) {}

NodeHarness::~NodeHarness() = default;
NodeHarness::NodeHarness(NodeHarness&&) noexcept = default;
NodeHarness& NodeHarness::operator=(NodeHarness&&) noexcept = default;

NodeHarness& NodeHarness::sync(const SyncSpec& spec) {
  impl_->sync = spec;
  return *this;
}

NodeHarness& NodeHarness::back_edge(const std::string& input) {
  impl_->back_edges.insert(input);
  return *this;
}

void NodeHarness::feed(const std::string& input, Packet packet) {
  if (impl_->factory.contract.find_input(input) == nullptr)
    throw std::invalid_argument(fmt::format("node type '{}' has no input '{}'", impl_->factory.contract.type(), input));
  impl_->fed[input].push_back(std::move(packet));
}

RunSummary NodeHarness::run(int threads) {
  Impl& im = *impl_;
  im.collected.clear();
  im.registry = std::make_unique<Registry>();
  const NodeContract& contract = im.factory.contract;
  im.registry->add(im.factory, "under test");

  std::vector<NodeSpec> specs;
  NodeSpec tested;
  tested.name = "node";
  tested.type = contract.type();
  for (const auto& [k, v] : im.params) {
    ParamText p{k, false, v, {}, {}, {}, {}, false, {}};
    if (auto items = parse_flow_list(v)) {  // "[1, 2]": a list, as in YAML flow style
      p.is_list = true;
      p.items = *items;
    }
    tested.params.push_back(p);
  }
  if (im.sync) {
    SyncText s;
    s.policy = im.sync->policy;
    s.tolerance_s = ns_to_seconds(im.sync->tolerance);
    s.primary = contract.inputs().at(static_cast<std::size_t>(im.sync->primary)).name;
    tested.sync = s;
  }
  for (const auto& port : contract.inputs()) {
    if (port.optional && !im.fed.count(port.name)) continue;
    const std::string feeder_type = "harness_feed_" + port.name;
    NodeContract c(feeder_type, "feeds the harness input");
    c.add_output(PortSpec{"out", port.type, "", false, {}, {}});
    const std::vector<Packet>* packets = &im.fed[port.name];
    im.registry->add(NodeFactory{c, [packets] { return std::unique_ptr<Node>(new Feeder(packets)); }}, "harness");
    NodeSpec feeder;
    feeder.name = "feed_" + port.name;
    feeder.type = feeder_type;
    specs.push_back(feeder);
    tested.inputs.push_back(Connection{port.name, feeder.name, "out", im.back_edges.count(port.name) > 0, 0, {}, {}, {}});
  }
  specs.push_back(tested);
  for (const auto& port : contract.outputs()) {
    const std::string collector_type = "harness_collect_" + port.name;
    NodeContract c(collector_type, "collects a harness output");
    c.add_input(PortSpec{"in", kAnyType, "", false, {}, {}});
    std::vector<Packet>* out = &im.collected[port.name];
    im.registry->add(NodeFactory{c, [out] { return std::unique_ptr<Node>(new Collector(out)); }}, "harness");
    NodeSpec collector;
    collector.name = "collect_" + port.name;
    collector.type = collector_type;
    collector.inputs.push_back(Connection{"in", "node", port.name, false, 0, {}, {}, {}});
    specs.push_back(collector);
  }
  Graph graph = build_graph("harness", specs, *im.registry);
  ExecutorOptions options;
  options.threads = threads;
  Executor executor(graph, options);
  return executor.run();
}

const std::vector<Packet>& NodeHarness::outputs(const std::string& port) const {
  auto it = impl_->collected.find(port);
  if (it == impl_->collected.end())
    throw std::invalid_argument(
        fmt::format("node type '{}' has no output '{}' (or run() was not called)", impl_->factory.contract.type(), port));
  return it->second;
}

}  // namespace percept
