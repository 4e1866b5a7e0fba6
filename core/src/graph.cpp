#include "percept/runtime/graph.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include <filesystem>
#include <functional>
#include <map>
#include <set>

#include "percept/runtime/registry.hpp"

namespace percept {

int Graph::find(const std::string& node_name) const {
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].name == node_name) return static_cast<int>(i);
  return -1;
}

namespace {

std::string describe_node(const GraphNode& n) { return fmt::format("'{}' ({})", n.name, n.contract().type()); }

std::vector<std::string> names_of(const std::vector<PortSpec>& ports) {
  std::vector<std::string> out;
  for (const auto& p : ports) out.push_back(p.name);
  return out;
}

std::string list_or_none(const std::vector<std::string>& names) {
  if (names.empty()) return "none";
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + ("'" + names[i] + "'");
  return out;
}

void resolve_params(const NodeSpec& spec, GraphNode& node, Diagnostics& diag) {
  const NodeContract& contract = node.contract();
  std::set<std::string> given;
  for (const auto& p : spec.params) {
    const ParamSpec* ps = contract.find_param(p.name);
    if (ps == nullptr) {
      std::vector<std::string> names;
      for (const auto& s : contract.params()) names.push_back(s.name);
      std::string hint = did_you_mean(p.name, names);
      diag.error(p.key_where,
                 fmt::format("unknown parameter '{}' of node {}{}", p.name, describe_node(node), hint.empty() ? "" : "; " + hint),
                 fmt::format("parameters of {} are {} (see `percept inspect {}`)", contract.type(), list_or_none(names), contract.type()));
      continue;
    }
    given.insert(p.name);
    if (p.unresolved) continue;
    auto parsed = p.is_list ? parse_param_list(*ps, p.items) : parse_param(*ps, p.text);
    if (auto* reason = std::get_if<std::string>(&parsed)) {
      diag.error(p.where,
                 fmt::format("parameter '{}' of node {}: {}{}", p.name, describe_node(node), *reason,
                             p.origin.empty() ? "" : " (" + p.origin + ")"),
                 fmt::format("give {} {}", p.name, ps->expectation()));
      continue;
    }
    ParamValue value = std::get<ParamValue>(parsed);
    if (auto problem = check_param(*ps, value)) {
      diag.error(p.where,
                 fmt::format("parameter '{}' of node {}: {}{}", p.name, describe_node(node), *problem,
                             p.origin.empty() ? "" : " (" + p.origin + ")"),
                 fmt::format("give {} {}{}", p.name, ps->expectation(), ps->doc.empty() ? "" : " (" + p.name + ": " + ps->doc + ")"));
      continue;
    }
    node.params.set(p.name, std::move(value));
  }
  for (const auto& ps : contract.params()) {
    if (given.count(ps.name)) continue;
    if (ps.default_value) {
      node.params.set(ps.name, *ps.default_value);
    } else {
      diag.error(spec.where, fmt::format("node {} is missing required parameter '{}' ({})", describe_node(node), ps.name, ps.doc),
                 fmt::format("add `{}: <{}>` under nodes.{}.params", ps.name, ps.expectation(), node.name));
    }
  }
}

// The nodes the registry knows, in the order of the specs; an unknown type or a name given twice is
// reported, and the node left out.
void create_nodes(const std::vector<NodeSpec>& specs, const Registry& registry, Diagnostics& diag, Graph& graph,
                  std::vector<const NodeSpec*>& spec_of, std::set<std::string>& unbuildable) {
  std::set<std::string> names;
  for (const auto& spec : specs) {
    if (!names.insert(spec.name).second) {
      diag.error(spec.where, fmt::format("node '{}' is defined twice", spec.name), "give every node a unique name");
      continue;
    }
    const RegisteredNode* reg = registry.find(spec.type);
    if (reg == nullptr) {
      unbuildable.insert(spec.name);
      std::string hint = did_you_mean(spec.type, registry.node_types());
      diag.error(spec.type_where,
                 fmt::format("unknown node type '{}' for node '{}'{}", spec.type, spec.name, hint.empty() ? "" : "; " + hint),
                 registry.unknown_type_fix());
      continue;
    }
    GraphNode node;
    node.name = spec.name;
    node.factory = reg->factory;
    node.library = reg->library->name;
    node.where = spec.where;
    node.inputs.resize(node.contract().inputs().size());
    node.output_types.resize(node.contract().outputs().size());
    for (std::size_t i = 0; i < node.output_types.size(); ++i) node.output_types[i] = node.contract().outputs()[i].type;
    graph.nodes.push_back(std::move(node));
    spec_of.push_back(&spec);
  }
}

// Two nodes writing one file would garble it; devices (/dev/null) may be shared. `written_by` maps
// each file written so far to its node.
void check_files_written(const GraphNode& node, const NodeSpec& spec, std::map<std::string, std::string>& written_by, Diagnostics& diag) {
  for (const auto& [param, file] : files_written_by(node)) {
    if (file.starts_with("/dev/")) continue;
    const auto [it, first] = written_by.emplace(file, node.name);
    if (first) continue;
    SourceLocation at = spec.where;
    for (const ParamText& p : spec.params)
      if (p.name == param) at = p.where;
    diag.error(at,
               fmt::format("node {} writes '{}', which node '{}' writes too", describe_node(node),
                           std::get<std::string>(node.params.value(param)), it->second),
               fmt::format("give each a file of its own (nodes.{}.params.{})", node.name, param));
  }
}

// The node's connections, each checked: the input exists, the producer and its output exist, a
// control input is a back-edge, the queue is valid. Returns the inputs a connection was attempted
// for (a broken connection is reported once, not also as missing).
std::set<std::string> connect_inputs(GraphNode& node, const NodeSpec& spec, const Graph& graph, const std::vector<NodeSpec>& specs,
                                     const std::set<std::string>& unbuildable, Diagnostics& diag) {
  const NodeContract& contract = node.contract();
  std::set<std::string> attempted;
  for (const auto& c : spec.inputs) {
    attempted.insert(c.to_port);
    int to_port = -1;
    for (std::size_t i = 0; i < contract.inputs().size(); ++i)
      if (contract.inputs()[i].name == c.to_port) to_port = static_cast<int>(i);
    if (to_port < 0) {
      auto inputs = names_of(contract.inputs());
      std::string hint = did_you_mean(c.to_port, inputs);
      diag.error(c.port_where, fmt::format("node {} has no input '{}'{}", describe_node(node), c.to_port, hint.empty() ? "" : "; " + hint),
                 fmt::format("inputs of {} are {}", contract.type(), list_or_none(inputs)));
      continue;
    }
    int from = graph.find(c.from_node);
    if (from < 0 && unbuildable.count(c.from_node)) continue;
    if (from < 0) {
      std::vector<std::string> all;
      for (const auto& s : specs) all.push_back(s.name);
      std::string hint = did_you_mean(c.from_node, all);
      diag.error(c.where,
                 fmt::format("input '{}' of node {} connects to unknown node '{}'{}", c.to_port, describe_node(node), c.from_node,
                             hint.empty() ? "" : "; " + hint),
                 "write the connection as <node>.<output port> naming a node of this pipeline");
      continue;
    }
    const GraphNode& producer = graph.nodes[static_cast<std::size_t>(from)];
    int from_port = -1;
    for (std::size_t i = 0; i < producer.contract().outputs().size(); ++i)
      if (producer.contract().outputs()[i].name == c.from_port) from_port = static_cast<int>(i);
    if (from_port < 0) {
      auto outputs = names_of(producer.contract().outputs());
      std::string hint = did_you_mean(c.from_port, outputs);
      diag.error(c.where,
                 fmt::format("input '{}' of node {} connects to '{}.{}', but {} has no output '{}'{}", c.to_port, describe_node(node),
                             c.from_node, c.from_port, describe_node(producer), c.from_port, hint.empty() ? "" : "; " + hint),
                 fmt::format("outputs of {} are {}", producer.contract().type(), list_or_none(outputs)));
      continue;
    }
    if (contract.has_control_inputs() && !c.back_edge) {
      diag.error(c.where,
                 fmt::format("input '{}' of node {} is a control input of a source, so it must be a back-edge (the source runs on "
                             "its own clock and reads the latest value before each output)",
                             c.to_port, describe_node(node)),
                 fmt::format("write `{}: {{from: {}.{}, back_edge: true}}`", c.to_port, c.from_node, c.from_port));
      continue;
    }
    GraphEdge edge{from, from_port, to_port, c.back_edge, 0, QueuePolicy::kBlock};
    if (c.queue < 0)
      diag.error(c.where, fmt::format("queue capacity of input '{}' of node {} is negative ({})", c.to_port, describe_node(node), c.queue),
                 "give a capacity >= 1, or leave it out for the executor's default");
    edge.capacity = static_cast<std::size_t>(std::max<std::int64_t>(0, c.queue));
    if (c.policy == "drop_oldest") {
      edge.policy = QueuePolicy::kDropOldest;
    } else if (!c.policy.empty() && c.policy != "block") {
      diag.error(c.where, fmt::format("unknown queue policy '{}' for input '{}' of node {}", c.policy, c.to_port, describe_node(node)),
                 "use `policy: block` (the producer waits) or `policy: drop_oldest`");
    }
    node.inputs[static_cast<std::size_t>(to_port)] = edge;
  }
  return attempted;
}

// Every required input connected, and enough connected that the node ever runs.
void check_inputs_make_sets(const GraphNode& node, const NodeSpec& spec, const std::set<std::string>& attempted, Diagnostics& diag) {
  const NodeContract& contract = node.contract();
  for (std::size_t i = 0; i < contract.inputs().size(); ++i) {
    const PortSpec& port = contract.inputs()[i];
    if (!node.inputs[i] && !contract.may_stay_unconnected(port) && !attempted.count(port.name))
      diag.error(spec.where, fmt::format("required input '{}' ({}) of node {} is not connected", port.name, port.type, describe_node(node)),
                 fmt::format("add `{}: <node>.<port>` under nodes.{}.inputs", port.name, node.name));
  }
  // A node whose inputs are all optional and none connected gets no input set, ever: it would be
  // opened and closed and do nothing (typically a variant's misspelt node name, or a lost line).
  if (!contract.inputs().empty() && !contract.has_control_inputs() && attempted.empty() &&
      std::all_of(contract.inputs().begin(), contract.inputs().end(), [](const PortSpec& port) { return port.optional; }) &&
      std::none_of(node.inputs.begin(), node.inputs.end(), [](const auto& e) { return e.has_value(); })) {
    const std::vector<std::string> ports = names_of(contract.inputs());
    diag.error(spec.where,
               fmt::format("node {} has none of its inputs connected ({}: each optional, but one is needed), so it would never run",
                           describe_node(node), fmt::join(ports, ", ")),
               fmt::format("connect one under nodes.{}.inputs (`{}: <node>.<port>`), or remove the node", node.name, ports.front()));
  }
  // Only forward inputs make input sets; a back-edge holds the latest value for them. A node fed
  // by back-edges alone would never run, and neither would anything downstream of it.
  if (!contract.has_control_inputs() && std::any_of(node.inputs.begin(), node.inputs.end(), [](const auto& e) { return e.has_value(); }) &&
      std::none_of(node.inputs.begin(), node.inputs.end(), [](const auto& e) { return e && !e->back_edge; })) {
    std::vector<std::string> ports;
    for (std::size_t i = 0; i < node.inputs.size(); ++i)
      if (node.inputs[i]) ports.push_back(contract.inputs()[i].name);
    diag.error(spec.where,
               fmt::format("node {} is fed only through back-edges ({}), so it would never run: a back-edge holds the latest value "
                           "for the input sets that the node's other inputs make",
                           describe_node(node), fmt::join(ports, ", ")),
               "connect an input of the node without `back_edge: true`; of a cycle, mark as back-edge the connection that feeds a "
               "value back to a node with another input");
  }
}

void resolve_sync(GraphNode& node, const NodeSpec& spec, Diagnostics& diag) {
  const NodeContract& contract = node.contract();
  if (!spec.sync) return;
  const SyncText& s = *spec.sync;
  const auto& policies = sync_policy_names();
  if (std::find(policies.begin(), policies.end(), s.policy) == policies.end()) {
    diag.error(s.where, fmt::format("unknown sync policy '{}' for node '{}'", s.policy, node.name), "use one of: exact, nearest, latest");
  } else {
    node.sync.policy = s.policy;
  }
  // Beyond kLargestSeconds the nanoseconds overflow (and .nan compares false to everything).
  if (!(s.tolerance_s >= 0 && s.tolerance_s <= kLargestSeconds))
    diag.error(s.where, fmt::format("sync tolerance of node '{}' is {} s", node.name, s.tolerance_s),
               fmt::format("give a finite tolerance in seconds from 0 to {:.3g}", kLargestSeconds));
  else
    node.sync.tolerance = seconds_to_ns(s.tolerance_s);
  if (!s.primary.empty()) {
    const PortSpec* p = contract.find_input(s.primary);
    if (p == nullptr)
      diag.error(s.where, fmt::format("sync primary '{}' of node {} is not one of its inputs", s.primary, describe_node(node)),
                 fmt::format("inputs of {} are {}", contract.type(), list_or_none(names_of(contract.inputs()))));
    else
      node.sync.primary = static_cast<int>(p - contract.inputs().data());
  }
  // The primary drives the node: one input set per packet of it. A back-edge only ever holds
  // the latest value before a set, so it cannot drive one, and neither can an unconnected port.
  if (node.sync.policy != "exact" && !node.inputs.empty()) {
    const auto primary = static_cast<std::size_t>(node.sync.primary);
    const auto& driver = node.inputs[primary];
    if (std::none_of(node.inputs.begin(), node.inputs.end(), [](const auto& e) { return e && !e->back_edge; }))
      diag.error(s.where,
                 fmt::format("sync policy '{}' of node {} needs a forward input to drive it, but none is connected", node.sync.policy,
                             describe_node(node)),
                 "connect an input without `back_edge: true`, or use `sync: exact`");
    else if (!s.primary.empty() && contract.find_input(s.primary) != nullptr && (!driver || driver->back_edge))
      diag.error(
          s.where,
          fmt::format("sync primary '{}' of node {} is {}, so it cannot drive the node", contract.inputs()[primary].name,
                      describe_node(node), driver ? "a back-edge (it only holds the latest value before each set)" : "not connected"),
          "name a connected input without `back_edge: true` as `primary`");
  }
}

void resolve_following_types(Graph& graph) {
  for (bool changed = true; changed;) {
    changed = false;
    for (auto& node : graph.nodes) {
      for (std::size_t o = 0; o < node.output_types.size(); ++o) {
        const PortSpec& out = node.contract().outputs()[o];
        if (out.type_follows.empty() || node.output_types[o] != kAnyType) continue;
        const PortSpec* in = node.contract().find_input(out.type_follows);
        if (in == nullptr) continue;
        const auto& edge = node.inputs[static_cast<std::size_t>(in - node.contract().inputs().data())];
        if (!edge) continue;
        const std::string& upstream =
            graph.nodes[static_cast<std::size_t>(edge->from_node)].output_types[static_cast<std::size_t>(edge->from_port)];
        if (upstream != kAnyType) {
          node.output_types[o] = upstream;
          changed = true;
        }
      }
    }
  }
}

void check_connection_types(const Graph& graph, const std::vector<const NodeSpec*>& spec_of, Diagnostics& diag) {
  for (std::size_t ni = 0; ni < graph.nodes.size(); ++ni) {
    const GraphNode& node = graph.nodes[ni];
    const NodeSpec& spec = *spec_of[ni];
    for (const auto& edge : node.inputs) {
      if (!edge) continue;
      const PortSpec& in = node.contract().inputs()[static_cast<std::size_t>(edge->to_port)];
      const GraphNode& producer = graph.nodes[static_cast<std::size_t>(edge->from_node)];
      const std::string& produced = producer.output_types[static_cast<std::size_t>(edge->from_port)];
      if (in.type == kAnyType || produced == kAnyType || in.type == produced) continue;
      std::vector<std::string> candidates;
      for (const auto& other : graph.nodes)
        for (std::size_t o = 0; o < other.output_types.size(); ++o)
          if (other.output_types[o] == in.type && other.name != node.name)
            candidates.push_back(other.name + "." + other.contract().outputs()[o].name);
      SourceLocation where = spec.where;
      for (const auto& c : spec.inputs)
        if (c.to_port == in.name) where = c.where;
      diag.error(
          where,
          fmt::format("input '{}' of node {} takes {}, but '{}.{}' ({}) produces {}", in.name, describe_node(node), in.type, producer.name,
                      producer.contract().outputs()[static_cast<std::size_t>(edge->from_port)].name, producer.contract().type(), produced),
          candidates.empty() ? fmt::format("connect '{}.{}' to an output of type {}", node.name, in.name, in.type)
                             : fmt::format("connect '{}.{}' to a {} output, e.g. '{}'", node.name, in.name, in.type, candidates.front()));
    }
  }
}

// Cycles not marked as back-edges are reported (the first, with the connection to mark); the
// topological order ignores back-edges.
void order_nodes(Graph& graph, Diagnostics& diag) {
  const std::size_t n = graph.nodes.size();
  std::vector<int> state(n, 0);  // 0 new, 1 on stack, 2 done
  std::vector<int> stack;
  bool cycle_reported = false;
  std::function<void(int)> visit = [&](int v) {
    state[static_cast<std::size_t>(v)] = 1;
    stack.push_back(v);
    for (const auto& edge : graph.nodes[static_cast<std::size_t>(v)].inputs) {
      if (!edge || edge->back_edge) continue;
      int u = edge->from_node;
      if (state[static_cast<std::size_t>(u)] == 1 && !cycle_reported) {
        cycle_reported = true;
        auto at = std::find(stack.begin(), stack.end(), u);
        std::string path;
        for (auto it = at; it != stack.end(); ++it) path += graph.nodes[static_cast<std::size_t>(*it)].name + " <- ";
        path += graph.nodes[static_cast<std::size_t>(u)].name;
        // Which connection to suggest: one into an input declared with an initial value (made to be
        // a back-edge), else one into a node that keeps another forward input (else that node would be
        // fed by back-edges alone), else the one that closed the cycle.
        struct Candidate {
          int consumer;
          const GraphEdge* edge;
        };
        std::vector<Candidate> cycle{{v, &*edge}};
        for (auto it = at; it + 1 != stack.end(); ++it)
          for (const auto& e : graph.nodes[static_cast<std::size_t>(*it)].inputs)
            if (e && !e->back_edge && e->from_node == *(it + 1)) {
              cycle.push_back({*it, &*e});
              break;
            }
        auto rank = [&](const Candidate& c) {
          const GraphNode& consumer = graph.nodes[static_cast<std::size_t>(c.consumer)];
          if (consumer.contract().inputs()[static_cast<std::size_t>(c.edge->to_port)].initial) return 2;
          return std::count_if(consumer.inputs.begin(), consumer.inputs.end(), [](const auto& e) { return e && !e->back_edge; }) > 1 ? 1
                                                                                                                                     : 0;
        };
        const Candidate best =
            *std::max_element(cycle.begin(), cycle.end(), [&](const Candidate& a, const Candidate& b) { return rank(a) < rank(b); });
        const GraphNode& consumer = graph.nodes[static_cast<std::size_t>(best.consumer)];
        const GraphNode& producer = graph.nodes[static_cast<std::size_t>(best.edge->from_node)];
        diag.error(graph.nodes[static_cast<std::size_t>(v)].where,
                   fmt::format("cycle without a back-edge: {} (each node reads from the next)", path),
                   fmt::format("mark one connection of the cycle as a back-edge, e.g. `{}: {{from: {}.{}, back_edge: true}}` under "
                               "nodes.{}.inputs, or remove the cycle",
                               consumer.contract().inputs()[static_cast<std::size_t>(best.edge->to_port)].name, producer.name,
                               producer.contract().outputs()[static_cast<std::size_t>(best.edge->from_port)].name, consumer.name));
      }
      if (state[static_cast<std::size_t>(u)] == 0) visit(u);
    }
    stack.pop_back();
    state[static_cast<std::size_t>(v)] = 2;
    graph.topological_order.push_back(v);
  };
  for (std::size_t v = 0; v < n; ++v)
    if (state[v] == 0) visit(static_cast<int>(v));
}

}  // namespace

Graph build_graph(const std::string& name, const std::vector<NodeSpec>& specs, const Registry& registry, Diagnostics& diag) {
  Graph graph;
  graph.name = name;
  std::vector<const NodeSpec*> spec_of;
  std::set<std::string> unbuildable;  // reported already; connections to them are not reported again
  create_nodes(specs, registry, diag, graph, spec_of, unbuildable);
  std::map<std::string, std::string> written_by;
  for (std::size_t ni = 0; ni < graph.nodes.size(); ++ni) {
    GraphNode& node = graph.nodes[ni];
    const NodeSpec& spec = *spec_of[ni];
    resolve_params(spec, node, diag);
    check_files_written(node, spec, written_by, diag);
    const std::set<std::string> attempted = connect_inputs(node, spec, graph, specs, unbuildable, diag);
    check_inputs_make_sets(node, spec, attempted, diag);
    resolve_sync(node, spec, diag);
  }
  resolve_following_types(graph);
  check_connection_types(graph, spec_of, diag);
  order_nodes(graph, diag);
  return graph;
}

Graph build_graph(const std::string& name, const std::vector<NodeSpec>& specs, const Registry& registry) {
  Diagnostics diag;
  Graph graph = build_graph(name, specs, registry, diag);
  if (!diag.empty()) throw InvalidPipeline(std::move(diag));
  return graph;
}

std::vector<std::pair<std::string, std::string>> files_written_by(const GraphNode& node) {
  std::vector<std::pair<std::string, std::string>> files;
  for (const ParamSpec& ps : node.contract().params()) {
    if (ps.type != ParamType::kPath || ps.must_exist || !node.params.has(ps.name)) continue;
    const auto* value = std::get_if<std::string>(&node.params.value(ps.name));
    if (value != nullptr && !value->empty()) files.emplace_back(ps.name, std::filesystem::path(*value).lexically_normal().string());
  }
  return files;
}

std::string to_dot(const Graph& graph) {
  std::string out = fmt::format("digraph \"{}\" {{\n  rankdir=LR;\n  node [shape=box, fontname=\"Helvetica\"];\n", graph.name);
  for (const auto& node : graph.nodes)
    out += fmt::format("  \"{}\" [label=\"{}\\n({})\"];\n", node.name, node.name, node.contract().type());
  for (const auto& node : graph.nodes)
    for (const auto& edge : node.inputs) {
      if (!edge) continue;
      const GraphNode& from = graph.nodes[static_cast<std::size_t>(edge->from_node)];
      out += fmt::format("  \"{}\" -> \"{}\" [label=\"{} → {}\\n{}\"{}];\n", from.name, node.name,
                         from.contract().outputs()[static_cast<std::size_t>(edge->from_port)].name,
                         node.contract().inputs()[static_cast<std::size_t>(edge->to_port)].name,
                         from.output_types[static_cast<std::size_t>(edge->from_port)],
                         edge->back_edge ? ", style=dashed, constraint=false" : "");
    }
  return out + "}\n";
}

}  // namespace percept
