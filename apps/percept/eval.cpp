// `percept eval RUN_DIR --truth RECORDING`: scores one run folder's estimates.csv against the truth
// of the recording it ran on (eval_metrics.hpp), per condition of the recording's conditions.json,
// and writes metrics.csv, metrics.md, periods.csv and two plots (error over time; estimate vs truth)
// into RUN_DIR/eval (or --out). The Markdown table is printed too.
#include <fmt/format.h>

#include <fstream>
#include <iterator>
#include <string>

#include "commands.hpp"
#include "eval_faces.hpp"
#include "eval_plots.hpp"
#include "eval_report.hpp"
#include "percept/output_file.hpp"

namespace percept::cli {

namespace {

// Data rows of a CSV file: its lines after the header.
std::size_t count_rows(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::size_t lines = 0;
  for (std::string line; std::getline(in, line);) lines += line.empty() ? 0 : 1;
  return lines > 0 ? lines - 1 : 0;
}

}  // namespace

int eval_run(const EvalArgs& args) {
  std::filesystem::path run = args.run_dir;
  if (!run.has_filename()) run = run.parent_path();  // "out/x/"
  const std::filesystem::path estimates = run / "estimates.csv";
  std::filesystem::path recording = args.truth, truth = recording;
  if (std::filesystem::is_directory(recording))
    truth = recording / "truth.csv";
  else
    recording = recording.parent_path();
  if (!std::filesystem::exists(estimates)) {
    fmt::print(stderr, "error: {} does not exist; a run folder holds estimates.csv (conventions.md \"Run folders\")\n", estimates.string());
    return kExitInvalid;
  }
  if (!std::filesystem::exists(truth)) {
    fmt::print(stderr, "error: {} does not exist; --truth names a recording folder (with truth.csv) or a truth.csv\n", truth.string());
    return kExitInvalid;
  }
  if (!(args.period > 0)) {
    fmt::print(stderr, "error: --period must be positive\n");
    return kExitInvalid;
  }
  std::vector<ScoredPeriod> periods;
  std::vector<std::string> labels;
  ScoredSeconds scored = ScoredSeconds::kPresent;
  try {
    scored = parse_scored_seconds(args.seconds);
    periods = score_run(read_estimates_csv(estimates), truth, seconds_to_ns(args.period), scored, estimates);
    labels = condition_labels(recording);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitInvalid;
  }
  // A run that stopped early is scored as it is, but not silently: its missing seconds are misses.
  std::string run_note;
  if (std::ifstream in(run / "summary.json"); in) {
    const std::string summary((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (summary.find("\"interrupted\": true") != std::string::npos)
      run_note = "the run was interrupted (summary.json), so the seconds after it stopped count as misses";
    else if (summary.find("\"failed\": true") != std::string::npos)
      run_note = "the run failed (summary.json), so the seconds after it stopped count as misses";
  }
  if (std::filesystem::file_size(estimates) > 0 && count_rows(estimates) == 0)
    run_note += (run_note.empty() ? "" : "; ") + std::string("estimates.csv holds no estimate, so every scored second is a miss");
  if (!run_note.empty()) fmt::print(stderr, "warning: {}: {}\n", run.string(), run_note);
  const Metrics m = summarize(periods);
  const std::filesystem::path out = args.out.empty() ? run / "eval" : std::filesystem::path(args.out);
  std::vector<std::pair<std::string, Metrics>> rows;
  std::string csv = metrics_csv_header();
  for (const auto& label : labels) {
    rows.emplace_back(label, m);
    csv += metrics_csv_row(label, m);
  }
  std::string md =
      fmt::format("Run `{}` against `{}` (`percept eval`; {} periods of {} s{}).\n\n{}", run.string(), truth.string(), periods.size(),
                  args.period, scored == ScoredSeconds::kPresent ? "" : "; " + scored_seconds_note(scored), metrics_markdown(rows));
  if (!run_note.empty()) md += "\nNote: " + run_note + ".\n";
  // A face detector's run (detections.csv) is also scored box by box against faces.csv.
  if (std::filesystem::exists(run / "detections.csv") && std::filesystem::exists(recording / "faces.csv")) {
    FaceScore faces;
    try {
      faces = score_faces(run / "detections.csv", recording);
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: {}\n", e.what());
      return kExitInvalid;
    }
    md += "\n" + face_score_markdown(faces);
    write_text_file((out / "faces.csv").string(), face_score_csv(faces));
  }
  write_text_file((out / "metrics.csv").string(), csv);
  write_text_file((out / "metrics.md").string(), md);
  write_text_file((out / "periods.csv").string(), periods_csv(periods));
  write_png(error_over_time_plot(periods, "absolute error per second: " + run.filename().string()), out / "error_over_time.png");
  write_png(estimate_vs_truth_plot(periods, "estimate vs truth: " + run.filename().string()), out / "estimate_vs_truth.png");
  fmt::print("{}\nwritten to {}\n", md, out.string());
  return kExitOk;
}

}  // namespace percept::cli
