// YAML pipelines. A pipeline file names its nodes, their types, parameters and input connections,
// default values of its variables, and named variants (patches of the base pipeline):
//
//   pipeline: tone_demo
//   doc: a sine tone, thinned out, written as CSV
//   defaults:
//     rate: 16000
//   nodes:
//     tone:
//       type: synthetic_source
//       params: {sample_rate: "${rate}", duration: 2.0}
//     thin:
//       type: throttle
//       inputs: {in: tone.frames}
//     csv:
//       type: csv_sink
//       inputs: {in: thin.out}
//       params: {path: "${out}/frames.csv"}
//   variants:
//     fast:
//       doc: a packet every 0.1 s
//       nodes:
//         thin: {params: {period: 0.1}}   # merge into an existing node
//         extra: {type: ..., inputs: ...} # add a node
//         csv: null                        # remove a node
//
// A patch that gives `type` replaces the node's parameters as well; without `type` its parameters
// and inputs are merged, and `port: null` disconnects an input. `--variant a+b` applies a then b.
// Variables `${name}` come from --set name=value, then from `defaults:`; `${out}` is the run's
// output folder. `--set node.param=value` overrides one parameter of one node.
// An input on a back-edge is written `{from: node.port, back_edge: true}`; an input with a bounded
// queue `{from: node.port, queue: 8, policy: drop_oldest}` (policy block, the default, makes the
// producer wait; drop_oldest drops and counts, and makes outputs depend on timing).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "percept/runtime/diagnostics.hpp"
#include "percept/runtime/graph.hpp"

namespace percept {

struct VariantSpec {
  std::string name;
  std::string doc;
  SourceLocation where;
  std::vector<std::string> patched_nodes;  // in file order, for listings
};

struct PipelineFile {
  std::filesystem::path path;
  std::string name;
  std::string doc;
  // Folders searched for plugin libraries (relative ones from the pipeline file's folder), and where
  // each is written.
  std::vector<std::string> plugin_path;
  std::vector<SourceLocation> plugin_path_where;
  std::map<std::string, std::string> defaults;
  std::vector<VariantSpec> variants;
};

struct PipelineRequest {
  std::filesystem::path path;
  std::map<std::string, std::string> variables;  // --set name=value (names without a dot)
  std::map<std::string, std::string> overrides;  // --set node.param=value
  std::string variant;                           // "", "base" or "a+b"
};

struct LoadedPipeline {
  PipelineFile file;
  std::vector<NodeSpec> nodes;                   // variants applied, variables substituted
  std::map<std::string, std::string> variables;  // every variable as used
};

// Reads a pipeline; throws InvalidPipeline with every syntax, structure, variable and variant
// problem. The nodes are not checked against the registry here (build_graph does that).
LoadedPipeline load_pipeline(const PipelineRequest& request);
// The same, adding problems to `diag` instead of throwing (so graph problems can join them).
LoadedPipeline load_pipeline(const PipelineRequest& request, Diagnostics& diag);
// Reads only the header and the variants (for `percept variants`).
PipelineFile read_pipeline_header(const std::filesystem::path& path);

}  // namespace percept
