// Test helper: runs a pipeline written inline as YAML with the real plugins and returns the files
// it wrote. Outputs go to a fresh temporary folder, the ${out} variable.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "percept/runtime/executor.hpp"
#include "percept/runtime/pipeline.hpp"
#include "percept/runtime/registry.hpp"

namespace percept::testing {

inline Registry& test_registry() {
  static Registry* r = [] {
    auto* reg = new Registry();
    reg->load_from({PERCEPT_PLUGIN_DIR, PERCEPT_TEST_PLUGIN_DIR});
    return reg;
  }();
  return *r;
}

// A new folder under the system's temporary directory, removed when the test program ends (set
// PERCEPT_KEEP_TEST_DIRS=1 to keep them for a look).
inline std::filesystem::path fresh_temp_dir(const std::string& tag) {
  struct Made {
    std::vector<std::filesystem::path> dirs;
    ~Made() {
      if (std::getenv("PERCEPT_KEEP_TEST_DIRS") != nullptr) return;
      std::error_code ignored;
      for (const auto& d : dirs) std::filesystem::remove_all(d, ignored);
    }
  };
  static Made made;
  static std::mt19937_64 rng{std::random_device{}()};
  auto dir = std::filesystem::temp_directory_path() / ("percept_test_" + tag + "_" + std::to_string(rng()));
  std::filesystem::create_directories(dir);
  made.dirs.push_back(dir);
  return dir;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::vector<std::string> read_lines(const std::filesystem::path& p) {
  std::vector<std::string> lines;
  std::istringstream in(read_file(p));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

struct PipelineRun {
  std::filesystem::path out;
  RunSummary summary;
  std::map<std::string, std::string> files;  // file name -> content
};

inline Graph graph_from_yaml(const std::string& yaml, const std::filesystem::path& out, const std::string& variant = "") {
  auto file = out / "pipeline.yaml";
  std::ofstream(file) << yaml;
  PipelineRequest request;
  request.path = file;
  request.variables["out"] = out.string();
  request.variant = variant;
  LoadedPipeline loaded = load_pipeline(request);
  return build_graph(loaded.file.name, loaded.nodes, test_registry());
}

inline PipelineRun run_yaml(const std::string& yaml, int threads = 1, const std::string& tag = "run") {
  PipelineRun run;
  run.out = fresh_temp_dir(tag);
  Graph graph = graph_from_yaml(yaml, run.out);
  ExecutorOptions options;
  options.threads = threads;
  Executor executor(graph, options);
  run.summary = executor.run();
  for (const auto& entry : std::filesystem::directory_iterator(run.out))
    if (entry.path().filename() != "pipeline.yaml") run.files[entry.path().filename().string()] = read_file(entry.path());
  return run;
}

// The `detail` of every Event in a JSON-lines file written by jsonl_sink, in order.
inline std::vector<std::string> event_details(const std::string& jsonl) {
  std::vector<std::string> out;
  std::istringstream in(jsonl);
  for (std::string line; std::getline(in, line);) {
    auto key = line.find("\"detail\":\"");
    if (key == std::string::npos) continue;
    auto start = key + 10;
    out.push_back(line.substr(start, line.find('"', start) - start));
  }
  return out;
}

// The `value` of every Number in a JSON-lines file, in order.
inline std::vector<double> number_values(const std::string& jsonl) {
  std::vector<double> out;
  std::istringstream in(jsonl);
  for (std::string line; std::getline(in, line);) {
    auto key = line.find("\"value\":");
    if (key != std::string::npos) out.push_back(std::stod(line.substr(key + 8)));
  }
  return out;
}

}  // namespace percept::testing
