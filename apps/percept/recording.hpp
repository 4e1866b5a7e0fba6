// `percept record` and `percept info`: the command-line faces of recordings (percept/recording.hpp).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"

namespace percept::cli {

struct RecordArgs {
  RunArgs run;
  std::vector<std::string> streams;  // node.port or name=node.port
  std::string output;                // default <out>/recording.prec
};

// Runs a pipeline with a recorder attached to the named outputs (at most eight).
int record_pipeline(RecordArgs& args);
// Describes a recording: streams, types, packet counts, time span, and how the file ends.
int recording_info(const std::string& path);

// The two subcommands, registered on `app`; dispatch() runs the one that was given, if either was.
class RecordingCommands {
 public:
  RecordingCommands(CLI::App& app, const std::function<void(CLI::App*, PipelineArgs&)>& add_pipeline_options, int default_threads);
  std::optional<int> dispatch();

 private:
  CLI::App* record_ = nullptr;
  CLI::App* info_ = nullptr;
  RecordArgs record_args_;
  std::string info_path_;
};

}  // namespace percept::cli
