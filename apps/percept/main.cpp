#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <thread>

#include "commands.hpp"
#include "simulate.hpp"
#include "recording.hpp"

int main(int argc, char** argv) {
  using namespace percept::cli;
  CLI::App app{"percept: run and inspect perception pipelines of plugins"};
  app.require_subcommand(1);

  auto add_pipeline_options = [](CLI::App* sub, PipelineArgs& a) {
    sub->add_option("pipeline", a.path, "the pipeline YAML file")->required();
    sub->add_option("--set", a.sets, "name=value for a ${name} variable, or node.param=value")->take_all();
    sub->add_option("--variant", a.variant, "a variant of the pipeline, several joined with + (a+b), or base");
    sub->add_option("--out", a.out, "the output folder (default out/<pipeline name>), the ${out} variable");
  };

  RunArgs run;
  run.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  auto* run_cmd = app.add_subcommand("run", "run a pipeline");
  add_pipeline_options(run_cmd, run.pipeline);
  run_cmd->add_option("--threads", run.threads, "worker threads (outputs are identical for any number)")->check(CLI::Range(1, 256));
  run_cmd->add_flag("--quiet", run.quiet, "no progress and no summary table");
  run_cmd->add_flag("--live", run.live, "live devices: every edge gets a bounded queue (see `queue:` and `policy:` of an input)");
  run_cmd->add_option("--rate", run.rate, "replay files paced at this multiple of real time (1 = real time); default as fast as possible")
      ->check(CLI::PositiveNumber);

  PipelineArgs validate;
  auto* validate_cmd = app.add_subcommand("validate", "check a pipeline without running it");
  add_pipeline_options(validate_cmd, validate);

  PipelineArgs graph;
  auto* graph_cmd = app.add_subcommand("graph", "print a pipeline as Graphviz DOT");
  add_pipeline_options(graph_cmd, graph);

  std::string variants_path;
  auto* variants_cmd = app.add_subcommand("variants", "list the variants of a pipeline");
  variants_cmd->add_option("pipeline", variants_path, "the pipeline YAML file")->required();

  auto* plugins_cmd = app.add_subcommand("plugins", "list every node type with its library and doc");
  std::string node_type;
  auto* inspect_cmd = app.add_subcommand("inspect", "describe a node type: ports, parameters, library");
  inspect_cmd->add_option("node_type", node_type, "a node type, e.g. throttle")->required();
  auto* docs_cmd = app.add_subcommand("docs", "print the Markdown reference of every node type");
  SimulateCommand simulate(app);
  RecordingCommands recording(app, add_pipeline_options, run.threads);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitInvalid;
  }
  try {
    if (*run_cmd) return run_pipeline(run);
    if (*validate_cmd) return validate_pipeline(validate);
    if (*graph_cmd) return print_graph(graph);
    if (*variants_cmd) return list_variants(variants_path);
    if (*plugins_cmd) return list_plugins();
    if (*inspect_cmd) return inspect_node(node_type);
    if (*docs_cmd) return print_node_docs();
    if (auto code = simulate.dispatch()) return *code;
    if (auto code = recording.dispatch()) return *code;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitFailure;
  }
  return kExitInvalid;
}
