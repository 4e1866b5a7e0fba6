// The `percept` command line: one function per subcommand, each returning the process exit code
// (0 success, 2 invalid input or configuration, 1 failure while running).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "percept/runtime/pipeline.hpp"

namespace percept::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitInvalid = 2;
// A run on files stopped by a signal before its inputs ended (128 + SIGINT, as shells report it):
// its outputs are complete up to the stop, but they are not the whole run's.
inline constexpr int kExitInterrupted = 130;

struct PipelineArgs {
  std::string path;
  std::vector<std::string> sets;  // name=value or node.param=value
  std::string variant;
  std::string out;
  // Added to every node parameter named `seed` that is 0 or more (-1, "the scene's own", is kept): the
  // same pipeline with other random draws, for results that do not hang on one draw.
  std::int64_t seed_offset = 0;
  // A last change to the loaded pipeline before it is validated (`percept record` attaches a recorder).
  std::function<void(LoadedPipeline&)> amend;
  // Files the nodes read must exist (an error before anything runs); `validate` and `graph` only warn,
  // since a pipeline is valid before its recording exists.
  bool inputs_must_exist = true;
};

struct RunArgs {
  PipelineArgs pipeline;
  int threads = 1;
  bool quiet = false;
  bool live = false;  // bounded queues everywhere (devices)
  double rate = 0.0;  // > 0: pace sources at this multiple of real time
};

int run_pipeline(const RunArgs& args);
int validate_pipeline(const PipelineArgs& args);
int print_graph(const PipelineArgs& args);
int list_variants(const std::string& path);
// Prints a warning for every plugin library the registry refused, before any listing (stdout is
// flushed first, so the two streams never interleave mid-line).
void warn_about_refused_plugins(const Registry& registry);
int list_plugins();
int inspect_node(const std::string& type);
int print_node_docs();

// `percept train PIPELINE --dataset DIR`: runs the pipeline (its `train` variant when it has one and
// no --variant is given) over every recording of DIR/<split>, its likelihood_trainer nodes
// accumulating across them (train.cpp).
struct TrainArgs {
  PipelineArgs pipeline;
  std::string dataset;
  std::string split = "train";
  std::string tables;  // default <out>/likelihood_tables.yaml
  int threads = 1;
};
int train_pipeline(const TrainArgs& args);

// `percept eval RUN_DIR --truth RECORDING`: the metrics of one run folder per condition (eval.cpp).
struct EvalArgs {
  std::string run_dir;
  std::string truth;  // a recording folder (truth.csv, conditions.json) or a truth.csv
  std::string out;    // default <run_dir>/eval
  double period = 1.0;
  std::string seconds = "present";  // which seconds are scored: present, in_view, speaking (eval_metrics.hpp)
};
int eval_run(const EvalArgs& args);

// `percept compare PIPELINE --variants a,b --dataset DIR`: every variant over every recording of
// DIR/<split> (in parallel across runs), evaluated and compared with the first (compare.cpp).
struct CompareArgs {
  PipelineArgs pipeline;  // path, --set, --out (variant unused)
  std::string variants;   // comma-separated; "base" is the unpatched pipeline
  std::string dataset;
  std::string split = "test";
  int jobs = 1;
  int resamples = 2000;
  std::uint64_t seed = 1;
  double period = 1.0;
  bool resume = false;              // keep the runs an interrupted compare into the same --out completed
  std::string by = "condition";     // the conditions.json keys that make the columns, comma-separated
  std::string seconds = "present";  // which seconds are scored: present, in_view, speaking (eval_metrics.hpp)
  // Every variant runs on every recording once per offset (`percept run --seed-offset`); the runs of
  // a recording are pooled as if they were one longer recording, so the intervals stay paired.
  std::vector<std::int64_t> seed_offsets{0};
};
int compare_variants(const CompareArgs& args);

// What a run was asked to do, as its summary.json records it (`"request": …`): the --set values in
// order and a fingerprint (FNV-1a) of the pipeline file's text. `compare --resume` keeps an earlier
// run only when its request is the one it would make now.
std::string run_request_json(const std::vector<std::string>& sets, const std::filesystem::path& pipeline);

// The recording folders of a data set split (sub-folders holding truth.csv), sorted by name;
// prints the problem and returns nullopt when there are none.
std::optional<std::vector<std::filesystem::path>> dataset_recordings(const std::string& dataset, const std::string& split);
// False (with the problem printed) when `sets` gives `input` or `out`, which `command` sets itself for
// every recording of the data set: a user's value would win, and every run would read one recording.
bool sets_leave_the_recording_alone(const std::vector<std::string>& sets, std::string_view command);

// Shared by the pipeline commands: parses --set, loads the pipeline and the plugins it names, and
// builds the graph; prints every problem and returns nullopt-like failure through `exit_code`.
struct PreparedPipeline {
  LoadedPipeline loaded;
  Graph graph;
};
bool prepare(const PipelineArgs& args, PreparedPipeline& out, int& exit_code);

}  // namespace percept::cli
