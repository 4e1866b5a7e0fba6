// `percept train PIPELINE --dataset DIR`: the training phase (algorithms.md §A6) as a command. It
// runs the pipeline exactly as `percept run` does, once per recording folder of DIR/train (sorted by
// name, so the tables are reproducible), with `--set input=<recording>`. Every likelihood_trainer
// node of the pipeline writes the same table file, starting afresh on the first recording and
// accumulating on the others, and records the data set, the code revision and this command. The
// tables grow in the output folder and replace `--tables` (and its heat maps) only once every
// recording has run: an interrupted or failed training leaves the tables it would replace as they were.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <set>

#include "commands.hpp"
#include "likelihood_tables.hpp"
#include "revision.hpp"

namespace percept::cli {

bool sets_leave_the_recording_alone(const std::vector<std::string>& sets, std::string_view command) {
  for (const auto& s : sets)
    for (const std::string_view name : {"input", "out"})
      if (s.size() > name.size() && s.compare(0, name.size(), name) == 0 && s[name.size()] == '=') {
        fmt::print(stderr,
                   "error: --set {} cannot be given to `percept {}`: it sets `{}` itself for each recording of the data set\n"
                   "  fix: choose the recordings with --dataset and --split{}\n",
                   s, command, name, name == "out" ? ", and the output folder with --out" : "");
        return false;
      }
  return true;
}

std::optional<std::vector<std::filesystem::path>> dataset_recordings(const std::string& dataset, const std::string& split) {
  const std::filesystem::path dir = std::filesystem::path(dataset) / split;
  if (!std::filesystem::is_directory(dir)) {
    fmt::print(stderr, "error: '{}' is not a folder; a data set holds its recordings in train/, val/ and test/ (conventions.md)\n",
               dir.string());
    return std::nullopt;
  }
  std::vector<std::filesystem::path> out;
  std::vector<std::filesystem::path> skipped;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (!entry.is_directory()) continue;
    if (entry.path().filename().string().starts_with(".")) {
      // `.name.part`: what an interrupted `percept simulate` left of a recording.
      fmt::print(stderr, "warning: skipping the hidden folder '{}' (an unfinished simulation leaves one)\n", entry.path().string());
      continue;
    }
    // truth.csv: a speaker recording; gt.txt: a ceiling (tracking) recording (conventions.md).
    if (std::filesystem::exists(entry.path() / "truth.csv") || std::filesystem::exists(entry.path() / "gt.txt"))
      out.push_back(entry.path());
    else
      skipped.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  std::sort(skipped.begin(), skipped.end());
  for (const auto& s : skipped)
    fmt::print(stderr, "warning: skipping '{}': it holds neither truth.csv nor gt.txt, so it is not a recording (conventions.md)\n",
               s.string());
  if (out.empty()) {
    fmt::print(stderr, "error: '{}' holds no recording folder (a sub-folder with truth.csv or gt.txt)\n", dir.string());
    return std::nullopt;
  }
  return out;
}

namespace {

// The files a likelihood_trainer writes for the table file `tables`: it and its two heat maps.
std::vector<std::filesystem::path> table_files(const std::filesystem::path& tables) {
  const std::filesystem::path stem = std::filesystem::path(tables).replace_extension();
  return {tables, stem.string() + "_audio.png", stem.string() + "_vision.png"};
}

// Copies `from` over `to` all at once (beside it, then renamed), across file systems too.
void replace_file(const std::filesystem::path& from, const std::filesystem::path& to) {
  if (to.has_parent_path()) std::filesystem::create_directories(to.parent_path());
  const std::filesystem::path part = to.string() + ".part";
  std::filesystem::copy_file(from, part, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::rename(part, to);
}

// A row without samples is a true bin the training never saw the speaker in: the rules then read it
// as flat (their smoothing), which is a table of less use than it looks.
void warn_about_untrained_rows(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) return;
  const fusion::LikelihoodTables t = fusion::load_likelihood_tables(file);
  for (const auto& [name, table] : {std::pair{"audio", &t.audio}, {"vision", &t.vision}}) {
    std::vector<std::string> empty;
    for (std::size_t k = 0; k < table->samples.size(); ++k)
      if (table->samples[k] == 0) empty.push_back(fmt::format("{} ({:g}–{:g}°)", k, t.edges_deg[k], t.edges_deg[k + 1]));
    if (!empty.empty())
      fmt::print(stderr,
                 "warning: {}: the {} table has no samples in {} of its {} rows: true bin{} {}; the fusion rules read those rows as "
                 "flat. Train on recordings with the speaker in every bin (algorithms.md §A6).\n",
                 file.string(), name, empty.size(), table->samples.size(), empty.size() == 1 ? "" : "s", fmt::join(empty, ", "));
  }
}

}  // namespace

int train_pipeline(const TrainArgs& args) {
  if (!sets_leave_the_recording_alone(args.pipeline.sets, "train")) return kExitInvalid;
  const auto recordings = dataset_recordings(args.dataset, args.split);
  if (!recordings) return kExitInvalid;
  PipelineArgs base = args.pipeline;
  std::set<std::string> variants;
  try {
    for (const auto& v : read_pipeline_header(base.path).variants) variants.insert(v.name);
  } catch (const InvalidPipeline& e) {
    fmt::print(stderr, "{}", e.diagnostics().format());
    return kExitInvalid;
  }
  if (base.variant.empty() && variants.count("train")) base.variant = "train";

  // The trainer nodes, from the pipeline as this variant builds it (validated on the first recording).
  std::vector<std::string> trainers;
  {
    PipelineArgs check = base;
    check.sets.push_back("input=" + recordings->front().string());
    PreparedPipeline p;
    int code = kExitOk;
    if (!prepare(check, p, code)) return code;
    for (const auto& n : p.loaded.nodes)
      if (n.type == "likelihood_trainer") trainers.push_back(n.name);
    if (base.out.empty()) base.out = "out/" + p.loaded.file.name + "-train";
  }
  if (trainers.empty()) {
    fmt::print(stderr, "error: {}{} has no likelihood_trainer node, so there is nothing to train\n", base.path,
               base.variant.empty() ? "" : " (variant " + base.variant + ")");
    return kExitInvalid;
  }
  const std::string tables = args.tables.empty() ? base.out + "/likelihood_tables.yaml" : args.tables;
  const std::string command =
      fmt::format("percept train {}{} --dataset {}{}", base.path, base.variant.empty() ? "" : " --variant " + base.variant, args.dataset,
                  args.split == "train" ? "" : " --split " + args.split);

  const std::filesystem::path working = std::filesystem::path(base.out) / "training" / std::filesystem::path(tables).filename();
  std::error_code ec;
  for (const auto& f : table_files(working)) std::filesystem::remove(f, ec);
  for (std::size_t i = 0; i < recordings->size(); ++i) {
    const std::filesystem::path& rec = (*recordings)[i];
    RunArgs run;
    run.pipeline = base;
    run.pipeline.out = (std::filesystem::path(base.out) / "runs" / rec.filename()).string();
    run.pipeline.sets.push_back("input=" + rec.string());
    for (const auto& t : trainers) {
      run.pipeline.sets.push_back(t + ".path=" + working.string());
      run.pipeline.sets.push_back(t + ".accumulate=" + std::string(i == 0 ? "false" : "true"));
      run.pipeline.sets.push_back(t + ".dataset=" + args.dataset);
      run.pipeline.sets.push_back(t + ".recording=" + args.split + "/" + rec.filename().string());
      run.pipeline.sets.push_back(t + ".revision=" + code_revision());
      run.pipeline.sets.push_back(t + ".command=" + command);
    }
    run.threads = args.threads;
    run.quiet = true;
    fmt::print(stderr, "[{}/{}] {}\n", i + 1, recordings->size(), rec.string());
    if (const int code = run_pipeline(run); code != kExitOk) {
      fmt::print(stderr, "training stopped at recording {} of {}{}: {} was not changed\n", i + 1, recordings->size(),
                 code == kExitInterrupted ? " (interrupted)" : "", tables);
      return code;
    }
  }
  try {
    const auto from = table_files(working), to = table_files(tables);
    for (std::size_t k = 0; k < from.size(); ++k)
      if (std::filesystem::exists(from[k])) replace_file(from[k], to[k]);
  } catch (const std::filesystem::filesystem_error& e) {
    fmt::print(stderr, "error: cannot write the trained tables to '{}': {}; they are in '{}'\n", tables, e.code().message(),
               working.string());
    return kExitFailure;
  }
  fmt::print("trained on {} recording{} of {}: {} (heat maps next to it)\n", recordings->size(), recordings->size() == 1 ? "" : "s",
             (std::filesystem::path(args.dataset) / args.split).string(), tables);
  warn_about_untrained_rows(tables);
  return kExitOk;
}

}  // namespace percept::cli
