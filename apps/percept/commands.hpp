// The `percept` command line: one function per subcommand, each returning the process exit code
// (0 success, 2 invalid input or configuration, 1 failure while running).
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "percept/runtime/pipeline.hpp"

namespace percept::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitInvalid = 2;

struct PipelineArgs {
  std::string path;
  std::vector<std::string> sets;  // name=value or node.param=value
  std::string variant;
  std::string out;
  // A last change to the loaded pipeline before it is validated (`percept record` attaches a recorder).
  std::function<void(LoadedPipeline&)> amend;
};

struct RunArgs {
  PipelineArgs pipeline;
  int threads = 1;
  bool quiet = false;
  bool live = false;   // bounded queues everywhere (devices)
  double rate = 0.0;   // > 0: pace sources at this multiple of real time
};

int run_pipeline(const RunArgs& args);
int validate_pipeline(const PipelineArgs& args);
int print_graph(const PipelineArgs& args);
int list_variants(const std::string& path);
int list_plugins();
int inspect_node(const std::string& type);
int print_node_docs();

// Shared by the pipeline commands: parses --set, loads the pipeline and the plugins it names, and
// builds the graph; prints every problem and returns nullopt-like failure through `exit_code`.
struct PreparedPipeline {
  LoadedPipeline loaded;
  Graph graph;
};
bool prepare(const PipelineArgs& args, PreparedPipeline& out, int& exit_code);

}  // namespace percept::cli
