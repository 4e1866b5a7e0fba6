// A validated graph of node instances, built programmatically (like Drake's DiagramBuilder) or from
// a YAML pipeline. build() checks everything at once: parameters against each node's declaration,
// connections (ports exist, types agree), required inputs, and cycles not marked as back-edges.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "percept/parameter.hpp"
#include "percept/plugin.hpp"
#include "percept/runtime/diagnostics.hpp"
#include "percept/runtime/sync_policy.hpp"

namespace percept {

class Registry;

struct ParamText {
  std::string name;
  bool is_list = false;
  std::string text;                        // scalar
  std::vector<std::string> items;          // list
  SourceLocation where;                    // of the value
  std::vector<SourceLocation> item_where;  // of each list item
  SourceLocation key_where;                // of the key
  bool unresolved = false;                 // an undefined variable was already reported
  std::string origin;                      // where a substituted value came from, for errors: "${period} = 'abc', from --set period=abc"
};

struct Connection {
  std::string to_port;
  std::string from_node;
  std::string from_port;
  bool back_edge = false;
  std::int64_t queue = 0;     // capacity of the edge's queue; 0: the executor's default
  std::string policy;         // "block" or "drop_oldest"; empty: block
  SourceLocation where;       // of the connection (`node.port`)
  SourceLocation port_where;  // of the input port's key
};

struct SyncText {
  std::string policy = "exact";
  double tolerance_s = 0.0;
  std::string primary;  // empty: the first declared input
  SourceLocation where;
};

struct NodeSpec {
  std::string name;
  std::string type;
  std::vector<ParamText> params;
  std::vector<Connection> inputs;
  std::optional<SyncText> sync;
  SourceLocation where;       // of the node's key
  SourceLocation type_where;  // of its type value
};

// What a full queue does: the producer waits (block), or the oldest queued packet is dropped and
// counted. Dropping makes outputs depend on timing, so it belongs to live pipelines.
enum class QueuePolicy { kBlock, kDropOldest };

struct GraphEdge {
  int from_node = -1;
  int from_port = -1;
  int to_port = -1;
  bool back_edge = false;
  std::size_t capacity = 0;  // 0: the executor's default (unbounded for files, bounded live)
  QueuePolicy policy = QueuePolicy::kBlock;
};

struct GraphNode {
  std::string name;
  const NodeFactory* factory = nullptr;
  std::string library;
  Parameters params;
  std::vector<std::optional<GraphEdge>> inputs;  // per declared input; nullopt = unconnected
  std::vector<std::string> output_types;         // resolved (Any outputs take their input's type)
  SyncSpec sync;
  SourceLocation where;

  const NodeContract& contract() const { return factory->contract; }
};

struct Graph {
  std::string name;
  std::vector<GraphNode> nodes;
  std::vector<int> topological_order;  // ignoring back-edges
  int find(const std::string& node_name) const;
};

// Checks and resolves `specs` against `registry`; throws InvalidPipeline listing every problem.
Graph build_graph(const std::string& name, const std::vector<NodeSpec>& specs, const Registry& registry);
// The same, adding problems to `diag`; the graph is usable only when `diag` stays empty.
Graph build_graph(const std::string& name, const std::vector<NodeSpec>& specs, const Registry& registry, Diagnostics& diag);

// The files `node` writes: each output path parameter (a path not required to exist) that has a
// non-empty value, as {parameter name, path made lexically normal}.
std::vector<std::pair<std::string, std::string>> files_written_by(const GraphNode& node);

// Graphviz DOT of a graph: nodes with their types, edges labelled with ports and types.
std::string to_dot(const Graph& graph);

}  // namespace percept
