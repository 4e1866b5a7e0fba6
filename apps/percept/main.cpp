#include <fmt/format.h>

#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <thread>
#include <vector>

#include "cli_checks.hpp"
#include "commands.hpp"
#include "percept/runtime/diagnostics.hpp"
#include "recording.hpp"
#include "simulate.hpp"

namespace {

// CLI11 reports a misspelled option as "arguments not expected: x --varaint", its value first: name
// each unknown option of the command with the nearest one it has. False when there is none to name.
bool name_unknown_options(const CLI::App& app, int argc, char** argv) {
  const CLI::App* command = nullptr;
  for (const CLI::App* sub : app.get_subcommands({}))
    if (argc > 1 && sub->get_name() == argv[1]) command = sub;
  if (command == nullptr) return false;
  std::vector<std::string> known;  // without the leading "--", which would make every name look near
  for (const CLI::Option* option : command->get_options())
    for (const std::string& name : option->get_lnames()) known.push_back(name);
  bool named = false;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;  // what follows is positional
    if (!arg.starts_with("--")) continue;
    const std::string word = arg.substr(2, arg.find('=') - 2);
    if (word.empty() || std::find(known.begin(), known.end(), word) != known.end()) continue;
    std::vector<std::string> near = percept::nearest_names(word, known);
    for (std::string& n : near) n = "'--" + n + "'";
    fmt::print(stderr, "error: unknown option '--{}' for `percept {}`{}\n", word, command->get_name(),
               near.empty() ? "" : fmt::format("; did you mean {}?", fmt::join(near, " or ")));
    named = true;
  }
  if (named) fmt::print(stderr, "  fix: `percept {} --help` lists its options\n", command->get_name());
  return named;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace percept::cli;
  // FFmpeg's decoder lines ("[mjpeg @ 0x…] overread 8") would interleave with the nodes' own errors and
  // warnings, which say the same in terms of the file and the time. OPENCV_FFMPEG_LOGLEVEL=24 shows
  // them (OpenCV then prints them on stdout); even AV_LOG_FATAL (8) lets MJPEG's "No JPEG data found"
  // through. Set before any thread starts (setenv is not thread-safe) and before OpenCV reads it.
  setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);  // AV_LOG_QUIET
  CLI::App app{"percept: run and inspect perception pipelines of plugins"};
  app.require_subcommand(1);

  // One value per --set (repeat it for more), so that the pipeline after it is not taken for one.
  auto add_set_option = [](CLI::App* sub, std::vector<std::string>& sets, const std::string& doc) {
    sub->add_option("--set", sets, doc + " (repeat for more)")
        ->expected(1)
        ->allow_extra_args(false)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  };
  auto add_pipeline_options = [&](CLI::App* sub, PipelineArgs& a) {
    sub->add_option("pipeline", a.path, "the pipeline YAML file")->required();
    add_set_option(sub, a.sets, "name=value for a ${name} variable, or node.param=value");
    sub->add_option("--variant", a.variant, "a variant of the pipeline, several joined with + (a+b), or base");
    sub->add_option("--out", a.out, "the output folder (default out/<pipeline name>), the ${out} variable")->check(kNotEmpty);
    sub->add_option("--seed-offset", a.seed_offset, "added to every node's `seed` of 0 or more: the same pipeline with other random draws")
        ->check(kWholeNumberAtLeastZero)
        ->capture_default_str();
  };

  RunArgs run;
  run.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  auto* run_cmd = app.add_subcommand("run", "run a pipeline");
  add_pipeline_options(run_cmd, run.pipeline);
  run_cmd->add_option("--threads", run.threads, "worker threads (outputs are identical for any number)")->check(CLI::Range(1, 256));
  run_cmd->add_flag("--quiet", run.quiet, "no progress and no summary table");
  run_cmd->add_flag("--live", run.live, "live devices: every edge gets a bounded queue (see `queue:` and `policy:` of an input)");
  run_cmd->add_option("--rate", run.rate, "replay files paced at this multiple of real time (1 = real time); default as fast as possible")
      ->check(kGreaterThanZero);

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
  TrainArgs train;
  train.threads = run.threads;
  auto* train_cmd = app.add_subcommand("train", "run a training pipeline over every recording of a data set's train/ split");
  add_pipeline_options(train_cmd, train.pipeline);
  train_cmd->add_option("--dataset", train.dataset, "the data set folder (train/, val/, test/ of recording folders)")->required();
  train_cmd->add_option("--split", train.split, "the split to train on")->capture_default_str();
  train_cmd->add_option("--tables", train.tables, "the table file to write (default <out>/likelihood_tables.yaml)");
  train_cmd->add_option("--threads", train.threads, "worker threads")->check(CLI::Range(1, 256));

  EvalArgs eval;
  auto* eval_cmd = app.add_subcommand("eval", "score a run folder's estimates against a recording's truth, per condition");
  eval_cmd->add_option("run_dir", eval.run_dir, "the run folder (estimates.csv)")->required();
  eval_cmd->add_option("--truth", eval.truth, "the recording folder (truth.csv, conditions.json) or a truth.csv")->required();
  eval_cmd->add_option("--out", eval.out, "where to write metrics and plots (default <run_dir>/eval)")->check(kNotEmpty);
  eval_cmd->add_option("--period", eval.period, "the estimates' period in seconds")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 3600.0));
  eval_cmd
      ->add_option("--seconds", eval.seconds,
                   "the seconds scored: present (speaking or in view), in_view (a visual branch's measure), speaking (an audio branch's)")
      ->check(CLI::IsMember({"present", "in_view", "speaking"}))
      ->capture_default_str();

  CompareArgs compare;
  auto* compare_cmd = app.add_subcommand("compare", "run variants of a pipeline over a data set and compare them with bootstrap intervals");
  compare_cmd->add_option("pipeline", compare.pipeline.path, "the pipeline YAML file")->required();
  compare_cmd
      ->add_option("--variants", compare.variants, "comma-separated variants (base: the unpatched pipeline); the first is the reference")
      ->required();
  compare_cmd->add_option("--dataset", compare.dataset, "the data set folder")->required();
  compare_cmd->add_option("--split", compare.split, "the split to score")->capture_default_str();
  compare_cmd->add_option("--jobs", compare.jobs, "runs at a time (each single-threaded)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  add_set_option(compare_cmd, compare.pipeline.sets, "name=value or node.param=value for every run");
  compare_cmd->add_option("--out", compare.pipeline.out, "the output folder (default out/compare-<pipeline name>)")->check(kNotEmpty);
  compare_cmd->add_option("--resamples", compare.resamples, "bootstrap resamples")->check(CLI::Range(100, 1000000))->capture_default_str();
  compare_cmd->add_option("--seed", compare.seed, "bootstrap seed")->check(kWholeNumberAtLeastZero)->capture_default_str();
  compare_cmd
      ->add_option("--seed-offsets", compare.seed_offsets,
                   "run every variant once per offset (percept run --seed-offset), pooling the runs of each recording, e.g. 0,10,20")
      ->delimiter(',')
      ->check(kWholeNumberAtLeastZero)
      ->capture_default_str();
  compare_cmd->add_flag(
      "--resume", compare.resume,
      "keep the runs an earlier compare into the same --out completed with the same --set values and pipeline file, run the rest");
  compare_cmd->add_option("--by", compare.by, "conditions.json keys whose values make the columns, comma-separated; * for every key")
      ->capture_default_str();
  compare_cmd->add_option("--period", compare.period, "the estimates' period in seconds")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 3600.0));
  compare_cmd
      ->add_option("--seconds", compare.seconds,
                   "the seconds scored: present (speaking or in view), in_view (a visual branch's measure), speaking (an audio branch's)")
      ->check(CLI::IsMember({"present", "in_view", "speaking"}))
      ->capture_default_str();

  SimulateCommand simulate(app);
  RecordingCommands recording(app, add_pipeline_options, run.threads);

  // CLI11 reads a misspelled command as a stray argument and asks for "a subcommand": name it instead.
  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> commands;
    for (const CLI::App* sub : app.get_subcommands({})) commands.push_back(sub->get_name());
    if (std::find(commands.begin(), commands.end(), argv[1]) == commands.end()) {
      const std::string hint = percept::did_you_mean(argv[1], commands);
      fmt::print(stderr, "error: unknown command '{}'{}\n  fix: the commands are {} (`percept --help`)\n", argv[1],
                 hint.empty() ? "" : "; " + hint, fmt::join(commands, ", "));
      return kExitInvalid;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ExtrasError& e) {
    if (!name_unknown_options(app, argc, argv)) app.exit(e);
    return kExitInvalid;
  } catch (const CLI::ParseError& e) {
    // CLI11 reports a missing required option before an unknown one, though the unknown one is
    // usually the required one misspelt (`--varaints`): name it too.
    name_unknown_options(app, argc, argv);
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
    if (*train_cmd) return train_pipeline(train);
    if (*eval_cmd) return eval_run(eval);
    if (*compare_cmd) return compare_variants(compare);
    if (auto code = simulate.dispatch()) return *code;
    if (auto code = recording.dispatch()) return *code;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitFailure;
  }
  return kExitInvalid;
}
