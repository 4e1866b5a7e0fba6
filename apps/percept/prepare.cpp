#include <fmt/format.h>

#include <filesystem>

#include "commands.hpp"
#include "percept/runtime/registry.hpp"

namespace percept::cli {

namespace {

// The load request of `args` (variables and node.param overrides from --set); false after printing
// an error when a --set is malformed.
bool request_of(const PipelineArgs& args, PipelineRequest& request) {
  request.path = args.path;
  request.variant = args.variant;
  for (const auto& s : args.sets) {
    auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) {
      fmt::print(stderr, "error: --set '{}' is not of the form name=value or node.param=value\n", s);
      return false;
    }
    std::string key = s.substr(0, eq), value = s.substr(eq + 1);
    (key.find('.') == std::string::npos ? request.variables : request.overrides)[key] = value;
  }
  if (!args.out.empty()) request.variables["out"] = args.out;
  return true;
}

// The files the nodes will read (parameters declared with ParamSpec::existing_file, and sources
// whose value names a file) that are not there or are folders, each at the YAML position of
// its value (of its node when the value is the default), with where a substituted value came from.
Diagnostics missing_inputs(const PreparedPipeline& p) {
  Diagnostics missing;
  for (const GraphNode& node : p.graph.nodes)
    for (const ParamSpec& spec : node.contract().params()) {
      if (!spec.must_exist) continue;
      const auto* path = std::get_if<std::string>(&node.params.value(spec.name));
      if (path == nullptr || path->empty() || (spec.names_a_file && !spec.names_a_file(*path))) continue;
      std::error_code ec;
      const auto status = std::filesystem::status(*path, ec);
      std::string problem;
      if (!std::filesystem::exists(status))
        problem = "does not exist";
      else if (std::filesystem::is_directory(status) && !spec.may_be_folder)
        problem = "is a folder, not a file";
      if (problem.empty()) continue;
      SourceLocation where = node.where;
      std::string origin;
      for (const NodeSpec& n : p.loaded.nodes)
        if (n.name == node.name)
          for (const ParamText& t : n.params)
            if (t.name == spec.name) {
              where = t.where;
              origin = t.origin;
            }
      missing.error(where,
                    fmt::format("parameter '{}' of node '{}' ({}): '{}' {}{}", spec.name, node.name, node.contract().type(), *path, problem,
                                origin.empty() ? "" : " (" + origin + ")"),
                    fmt::format("{}: {} (relative paths are taken from the folder percept runs in)", spec.name, spec.doc));
    }
  return missing;
}

}  // namespace

bool prepare(const PipelineArgs& args, PreparedPipeline& out, int& exit_code) {
  PipelineRequest request;
  if (!request_of(args, request)) {
    exit_code = kExitInvalid;
    return false;
  }
  Diagnostics diag;
  out.loaded = load_pipeline(request, diag);
  if (args.amend) args.amend(out.loaded);
  Registry& registry = Registry::global();
  std::vector<std::filesystem::path> extra(out.loaded.file.plugin_path.begin(), out.loaded.file.plugin_path.end());
  registry.load_from(extra);
  warn_about_refused_plugins(registry);
  out.graph = build_graph(out.loaded.file.name, out.loaded.nodes, registry, diag);
  if (!diag.empty()) {
    fmt::print(stderr, "{}", diag.format());
    exit_code = kExitInvalid;
    return false;
  }
  if (Diagnostics missing = missing_inputs(out); !missing.empty()) {
    if (args.inputs_must_exist) {
      fmt::print(stderr, "{}", missing.format());
      exit_code = kExitInvalid;
      return false;
    }
    std::string text = missing.format_problems();
    for (std::size_t at = text.find("error: "); at != std::string::npos; at = text.find("error: ", at)) text.replace(at, 7, "warning: ");
    fmt::print(stderr, "{}", text);
  }
  if (args.seed_offset != 0)
    for (GraphNode& node : out.graph.nodes) {
      if (!node.params.has("seed")) continue;
      const auto* seed = std::get_if<std::int64_t>(&node.params.value("seed"));
      if (seed && *seed >= 0) node.params.set("seed", *seed + args.seed_offset);
    }
  return true;
}

int validate_pipeline(const PipelineArgs& given) {
  PipelineArgs args = given;
  args.inputs_must_exist = false;
  PreparedPipeline p;
  int code = kExitOk;
  if (!prepare(args, p, code)) return code;
  if (!args.variant.empty()) {
    fmt::print("{}: valid ({} nodes, variant {})\n", args.path, p.graph.nodes.size(), args.variant);
    return kExitOk;
  }
  // Without --variant every variant is checked too: a patch naming a node or parameter that is not
  // there should not wait until someone runs that variant.
  std::size_t broken = 0;
  for (const auto& variant : p.loaded.file.variants) {
    PipelineArgs one = args;
    one.variant = variant.name;
    PipelineRequest request;
    request_of(one, request);
    Diagnostics diag;
    LoadedPipeline loaded = load_pipeline(request, diag);
    if (diag.empty()) build_graph(loaded.file.name, loaded.nodes, Registry::global(), diag);
    if (!diag.empty()) {
      ++broken;
      fmt::print(stderr, "variant '{}':\n{}", variant.name, diag.format());
    }
  }
  if (broken > 0) {
    fmt::print(stderr, "{} of {} variants are invalid (the base pipeline is valid)\n", broken, p.loaded.file.variants.size());
    return kExitInvalid;
  }
  fmt::print("{}: valid ({} nodes; {} variant{} checked)\n", args.path, p.graph.nodes.size(), p.loaded.file.variants.size(),
             p.loaded.file.variants.size() == 1 ? "" : "s");
  return kExitOk;
}

int print_graph(const PipelineArgs& given) {
  PipelineArgs args = given;
  args.inputs_must_exist = false;
  PreparedPipeline p;
  int code = kExitOk;
  if (!prepare(args, p, code)) return code;
  fmt::print("{}", to_dot(p.graph));
  return kExitOk;
}

int list_variants(const std::string& path) {
  try {
    PipelineFile file = read_pipeline_header(path);
    fmt::print("{:<20} {}\n", "base", "the pipeline as written");
    for (const auto& v : file.variants) {
      std::string nodes;
      for (const auto& n : v.patched_nodes) nodes += (nodes.empty() ? "" : ", ") + n;
      fmt::print("{:<20} {}{}\n", v.name, v.doc, nodes.empty() ? "" : " (patches: " + nodes + ")");
    }
  } catch (const InvalidPipeline& e) {
    fmt::print(stderr, "{}", e.diagnostics().format());
    return kExitInvalid;
  }
  return kExitOk;
}

}  // namespace percept::cli
