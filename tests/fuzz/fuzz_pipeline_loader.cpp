// libFuzzer target: the pipeline loader and the graph builder on arbitrary bytes as a YAML file, the
// base pipeline and up to three of its variants. Every problem must come back as InvalidPipeline (or
// as diagnostics); any other exception, a crash, a hang or a leak is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

#include "percept/runtime/pipeline.hpp"
#include "percept/runtime/registry.hpp"

namespace {

percept::Registry* g_registry = nullptr;
std::filesystem::path g_file;

void build(const percept::PipelineRequest& request) {
  percept::Diagnostics diag;
  percept::LoadedPipeline loaded = percept::load_pipeline(request, diag);
  percept::Graph graph = percept::build_graph(loaded.file.name, loaded.nodes, *g_registry, diag);
  if (diag.empty()) (void)percept::to_dot(graph);
  (void)diag.format();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  g_registry = new percept::Registry();  // never destroyed, like Registry::global()
  std::vector<std::filesystem::path> dirs;
  std::string_view list = PERCEPT_FUZZ_PLUGIN_DIRS;
  for (std::size_t start = 0; start <= list.size();) {
    const std::size_t colon = std::min(list.find(':', start), list.size());
    dirs.emplace_back(std::string(list.substr(start, colon - start)));
    start = colon + 1;
  }
  g_registry->load_from(dirs);
  if (g_registry->node_types().size() < 10) {
    std::fprintf(stderr, "fuzz_pipeline_loader: the plugins did not load (%zu node types)\n", g_registry->node_types().size());
    std::abort();
  }
  g_file = std::filesystem::temp_directory_path() / ("percept_fuzz_pipeline_" + std::to_string(::getpid()) + ".yaml");
  // libFuzzer ends a timed run with exit(): the last input's file would stay behind in /tmp.
  std::atexit([] {
    std::error_code ec;
    std::filesystem::remove(g_file, ec);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (std::FILE* f = std::fopen(g_file.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  percept::PipelineRequest request;
  request.path = g_file;
  request.variables["out"] = "/nonexistent/percept_fuzz_out";
  try {
    build(request);
    const percept::PipelineFile header = percept::read_pipeline_header(g_file);
    for (std::size_t i = 0; i < header.variants.size() && i < 3; ++i) {
      request.variant = header.variants[i].name;
      build(request);
    }
  } catch (const percept::InvalidPipeline&) {
  }
  return 0;
}
