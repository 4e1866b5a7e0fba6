// `percept compare PIPELINE --variants a,b,c --dataset DIR`: the framework's promise, fusion variants
// compared on the same recordings without recompiling. Every variant runs over every recording of
// DIR/test (or --split) as its own `percept run` process (--jobs at a time, each single-threaded; the
// outputs do not depend on the order), into <out>/runs/<variant>/<recording>/. Each run is scored as
// `percept eval` scores it; the periods of all recordings of a condition are pooled. The first
// variant is the reference: every other one gets the difference of each metric with a paired
// bootstrap 95% interval (compare_bootstrap.hpp) over the recordings of the condition (over its
// periods when it has a single recording). Writes compare.csv, compare.md (Markdown tables, the
// command above them) and report.html (self-contained: tables and plots), and prints compare.md.
// Runs of a tracking pipeline (a clear_mot.json and no estimates.csv) are pooled as CLEAR MOT counts
// instead (compare_tracks.hpp: MOTA with its interval, the seed's Table 1): compare.csv and compare.md.
// With --seed-offsets every variant runs once per offset (runs/<variant>/seed+<offset>/<recording>/):
// a particle filter that takes or loses its target at one frame goes another way for the rest of the
// recording, so one draw can move a total by points; the draws of a recording are pooled like one
// longer recording (the bootstrap stays paired over recordings), and a table shows each draw's total.
#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "commands.hpp"
#include "compare_bootstrap.hpp"
#include "compare_tracks.hpp"
#include "csv_cells.hpp"
#include "eval_faces.hpp"
#include "eval_plots.hpp"
#include "eval_report.hpp"
#include "percept/output_file.hpp"
#include "percept/text_quoting.hpp"

extern char** environ;

namespace percept::cli {

namespace {

// Ctrl-C reaches the runs too (one process group): each ends as an interrupted run; compare starts
// no new one and says how to go on.
volatile std::sig_atomic_t g_interrupted = 0;
void on_interrupt(int) { g_interrupted = 1; }

struct Job {
  std::string variant;
  std::int64_t seed_offset = 0;
  std::filesystem::path recording, out;
  int code = -1;
  std::vector<ScoredPeriod> periods;
  std::optional<ClearMotTotals> tracks;  // a tracking pipeline's run (clear_mot.json, no estimates.csv)
  std::string error;
};

// With --resume: a run folder whose summary.json says the variant ran to its end (not interrupted,
// not failed) with the same seed offset, the same --set values (the recording among them) and the
// same pipeline file is kept instead of run again; any other is run again.
bool completed_run(const std::filesystem::path& summary, const std::string& variant, std::int64_t seed_offset, const std::string& request) {
  std::ifstream in(summary);
  if (!in) return false;
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto has = [&](const std::string& s) { return text.find(s) != std::string::npos; };
  return has("\"interrupted\": false") && has(fmt::format("\"variant\": \"{}\"", variant)) &&
         has(fmt::format("\"seed_offset\": {},", seed_offset)) && has(fmt::format("\"request\": {},", request));
}

int spawn_and_wait(const std::vector<std::string>& argv, const std::filesystem::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return 127;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

struct MetricDef {
  const char* name;
  const char* title;
  bool percent;
  double (Metrics::*value)() const;
  PairedUnit (*unit)(const Metrics& a, const Metrics& b);
};

const MetricDef kMetrics[] = {
    {"accuracy_10deg", "Accuracy within ±10°", true, &Metrics::accuracy_10,
     [](const Metrics& a, const Metrics& b) {
       return PairedUnit{double(a.within_10), double(a.periods), double(b.within_10), double(b.periods)};
     }},
    {"mae_deg", "Mean absolute error (deg)", false, &Metrics::mae_deg,
     [](const Metrics& a, const Metrics& b) {
       return PairedUnit{a.error_sum, double(a.estimated), b.error_sum, double(b.estimated)};
     }},
    {"bin_accuracy", "Bin accuracy", true, &Metrics::bin_accuracy,
     [](const Metrics& a, const Metrics& b) {
       return PairedUnit{double(a.bin_correct), double(a.periods), double(b.bin_correct), double(b.periods)};
     }},
    {"one_bin_accuracy", "Accuracy within one bin", true, &Metrics::one_bin_accuracy,
     [](const Metrics& a, const Metrics& b) {
       return PairedUnit{double(a.within_one_bin), double(a.periods), double(b.within_one_bin), double(b.periods)};
     }},
    {"estimated_fraction", "Seconds with an estimate", true, &Metrics::estimated_fraction,
     [](const Metrics& a, const Metrics& b) {
       return PairedUnit{double(a.estimated), double(a.periods), double(b.estimated), double(b.periods)};
     }},
};

// Whether a run of `graph` writes `file`: some node's output path parameter names it.
bool writes(const Graph& graph, const std::filesystem::path& file) {
  const std::string wanted = file.lexically_normal().string();
  for (const GraphNode& node : graph.nodes)
    for (const auto& [param, written] : files_written_by(node))
      if (written == wanted) return true;
  return false;
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return out;
}

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto comma = text.find(',', start);
    std::string name = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!name.empty()) out.push_back(name);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

// One comparison: what was asked, checked; the recordings and their columns; a run per variant,
// recording and seed offset.
struct Comparison {
  explicit Comparison(const CompareArgs& a) : args(a) {}
  const CompareArgs& args;
  std::vector<std::string> variants;
  std::string pipeline_name;
  ScoredSeconds scored = ScoredSeconds::kPresent;
  std::vector<std::filesystem::path> recordings;
  std::filesystem::path out;
  // Conditions, in order of first appearance ("all" first), and the recordings of each; only the keys
  // asked for (--by) make columns.
  std::set<std::string> keys;
  std::vector<std::string> conditions;
  std::map<std::string, std::vector<std::size_t>> members;  // condition -> recording indices
  std::vector<Job> jobs;                                    // jobs[job_index(r, v, s)]

  const std::vector<std::int64_t>& offsets() const { return args.seed_offsets; }
  bool several_draws() const { return offsets().size() > 1 || offsets().front() != 0; }
  std::size_t job_index(std::size_t r, std::size_t v, std::size_t s) const { return (r * variants.size() + v) * offsets().size() + s; }
  // With one key the columns read better as its values alone.
  std::string column(const std::string& c) const {
    return keys.size() == 1 && !keys.count("*") && c != "all" ? c.substr(c.find('=') + 1) : c;
  }
};

// --seconds, --seed-offsets and --variants, and every variant named against the pipeline's.
bool check_request(Comparison& cmp) {
  const CompareArgs& args = cmp.args;
  try {
    cmp.scored = parse_scored_seconds(args.seconds);
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return false;
  }
  if (std::set<std::int64_t>(args.seed_offsets.begin(), args.seed_offsets.end()).size() != args.seed_offsets.size()) {
    fmt::print(stderr, "error: --seed-offsets {} names an offset twice; give each once, e.g. --seed-offsets 0,10,20\n",
               fmt::join(args.seed_offsets, ","));
    return false;
  }
  cmp.variants = split_names(args.variants);
  if (cmp.variants.empty()) {
    fmt::print(stderr, "error: --variants names no variant; give a comma-separated list, e.g. --variants bayes_av,audio_only\n");
    return false;
  }
  if (std::set<std::string>(cmp.variants.begin(), cmp.variants.end()).size() != cmp.variants.size()) {
    fmt::print(stderr, "error: --variants {} names a variant twice (its runs would share one folder); give each once\n", args.variants);
    return false;
  }
  std::set<std::string> defined{"base"};
  try {
    const PipelineFile header = read_pipeline_header(args.pipeline.path);
    cmp.pipeline_name = header.name;
    for (const auto& v : header.variants) defined.insert(v.name);
  } catch (const InvalidPipeline& e) {
    fmt::print(stderr, "{}", e.diagnostics().format());
    return false;
  }
  for (const auto& v : cmp.variants) {
    std::string rest = v;
    for (auto& c : rest) c = c == '+' ? ',' : c;  // a+b composes variants
    for (const auto& name : split_names(rest))
      if (!defined.count(name)) {  // base joined with others is the loader's to refuse (every_variant_builds)
        const std::vector<std::string> names(defined.begin(), defined.end());
        const std::string hint = did_you_mean(name, names);
        fmt::print(stderr, "error: unknown variant '{}' of {}{}\n  fix: variants of this pipeline: {}\n", name, args.pipeline.path,
                   hint.empty() ? "" : "; " + hint, fmt::join(names, ", "));
        return false;
      }
  }
  return true;
}

// Every variant must build, and write something compare can score, before anything runs (every
// problem of every variant at once).
bool every_variant_builds(const Comparison& cmp) {
  bool valid = true;
  for (const auto& v : cmp.variants) {
    PipelineArgs check = cmp.args.pipeline;
    check.variant = v;
    check.out = (cmp.out / "runs" / v).string();
    check.sets.push_back("input=" + cmp.recordings.front().string());
    PreparedPipeline p;
    int code = kExitOk;
    if (!prepare(check, p, code)) {
      valid = false;
    } else if (!writes(p.graph, std::filesystem::path(check.out) / "estimates.csv") &&
               !writes(p.graph, std::filesystem::path(check.out) / "clear_mot.json")) {
      fmt::print(
          stderr,
          "error: variant '{}' of {} writes neither ${{out}}/estimates.csv nor ${{out}}/clear_mot.json, so its runs cannot be scored\n"
          "  fix: compare variants that write one of them (a training variant is run by percept train)\n",
          v, cmp.args.pipeline.path);
      valid = false;
    }
  }
  return valid;
}

// The columns from the recordings' conditions.json, read before anything runs, so that a --by typo
// costs no runs (every key of conditions.json would repeat each recording many times).
bool group_by_condition(Comparison& cmp) {
  const std::string& by = cmp.args.by;
  for (const auto& k : split_names(by)) cmp.keys.insert(k);
  auto grouped_by = [&](const std::string& label) { return cmp.keys.count("*") || cmp.keys.count(label.substr(0, label.find('='))); };
  std::set<std::string> available;  // the keys the recordings' conditions.json have
  for (std::size_t r = 0; r < cmp.recordings.size(); ++r) {
    std::vector<std::string> labels;
    try {
      labels = condition_labels(cmp.recordings[r]);
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: {}\n", e.what());
      return false;
    }
    for (const auto& l : labels) {
      if (l != "all") available.insert(l.substr(0, l.find('=')));
      if (l != "all" && !grouped_by(l)) continue;
      if (!cmp.members.count(l)) cmp.conditions.push_back(l);
      cmp.members[l].push_back(r);
    }
  }
  for (const auto& k : cmp.keys) {
    if (k == "*" || available.count(k)) continue;
    const std::string listed = available.empty() ? "none" : fmt::format("{}", fmt::join(available, ", "));
    if (by != "condition") {
      fmt::print(stderr, "error: --by {}: no recording's conditions.json has the key '{}'\n  fix: keys there: {} (or * for all)\n", by, k,
                 listed);
      return false;
    }
    fmt::print(stderr,
               "note: the recordings' conditions.json have no key 'condition', so only 'all' is a column; --by KEY groups by one of: {}\n",
               listed);
  }
  return true;
}

void plan_jobs(Comparison& cmp) {
  for (const auto& rec : cmp.recordings)
    for (const auto& v : cmp.variants)
      for (const std::int64_t o : cmp.offsets()) {
        const auto dir =
            cmp.several_draws() ? cmp.out / "runs" / v / fmt::format("seed+{}", o) / rec.filename() : cmp.out / "runs" / v / rec.filename();
        cmp.jobs.push_back(Job{v, o, rec, dir, -1, {}, {}, {}});
      }
}

// Runs (or, with --resume, keeps) and scores one job.
void run_job(const Comparison& cmp, Job& job, bool& reused) {
  const CompareArgs& args = cmp.args;
  if (std::error_code ec; std::filesystem::create_directories(job.out, ec), ec) {
    job.error = fmt::format("cannot create the run folder '{}': {}", job.out.string(), ec.message());
    return;
  }
  std::vector<std::string> sets{"input=" + job.recording.string()};
  sets.insert(sets.end(), args.pipeline.sets.begin(), args.pipeline.sets.end());
  std::vector<std::string> argv{"percept",
                                "run",
                                args.pipeline.path,
                                "--seed-offset",
                                std::to_string(job.seed_offset),
                                "--variant",
                                job.variant,
                                "--out",
                                job.out.string(),
                                "--quiet",
                                "--threads",
                                "1"};
  for (const auto& s : sets) argv.insert(argv.end(), {"--set", s});  // one value per --set
  auto score = [&] {
    job.error.clear();
    try {
      if (!std::filesystem::exists(job.out / "estimates.csv") && std::filesystem::exists(job.out / "clear_mot.json"))
        job.tracks = read_clear_mot_json(job.out / "clear_mot.json");
      else
        job.periods = score_run(read_estimates_csv(job.out / "estimates.csv"), job.recording / "truth.csv", seconds_to_ns(args.period),
                                cmp.scored, job.out / "estimates.csv");
    } catch (const std::exception& e) {
      job.error = e.what();
    }
  };
  reused = args.resume && completed_run(job.out / "summary.json", job.variant, job.seed_offset, run_request_json(sets, args.pipeline.path));
  if (reused) score();
  if (reused && !job.error.empty()) reused = false;  // its outputs were damaged since: run it again
  if (!reused) {
    job.code = spawn_and_wait(argv, job.out / "run.log");
    if (job.code == 0) score();
  } else {
    job.code = 0;
  }
}

// --jobs workers over the jobs; kExitOk when every run was scored.
int run_jobs(Comparison& cmp) {
  std::atomic<std::size_t> next{0};
  std::mutex print;
  std::size_t done = 0;
  g_interrupted = 0;
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  auto worker = [&] {
    for (std::size_t i; !g_interrupted && (i = next++) < cmp.jobs.size();) {
      Job& job = cmp.jobs[i];
      bool reused = false;
      run_job(cmp, job, reused);
      std::lock_guard lock(print);
      ++done;
      fmt::print(stderr, "[{}/{}] {}{} on {}: {}\n", done, cmp.jobs.size(), job.variant,
                 cmp.several_draws() ? fmt::format(" (seed +{})", job.seed_offset) : "", job.recording.filename().string(),
                 job.code == 130 && g_interrupted ? std::string("interrupted")
                 : job.code == -1                 ? job.error  // it never ran
                 : job.code != 0                  ? fmt::format("failed (exit {}; see {})", job.code, (job.out / "run.log").string())
                 : job.error.empty()              ? (reused ? "ok (kept from an earlier run)" : "ok")
                                                  : job.error);
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::max(1, cmp.args.jobs); ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (g_interrupted) {
    fmt::print(stderr, "interrupted after {} of {} runs; nothing was compared. To go on, run the same command with --resume{}\n", done,
               cmp.jobs.size(), cmp.args.pipeline.out.empty() ? fmt::format(" (the runs are in {})", cmp.out.string()) : "");
    return 130;
  }
  const auto failed = std::count_if(cmp.jobs.begin(), cmp.jobs.end(), [](const Job& j) { return j.code != 0 || !j.error.empty(); });
  if (failed > 0) {
    fmt::print(stderr, "error: {} run(s) failed; nothing was compared\n", failed);
    return kExitFailure;
  }
  return kExitOk;
}

// What every report opens with: the command that made it and the recordings it covers.
struct Report {
  std::string command, md, csv;
};

Report report_head(const Comparison& cmp) {
  const CompareArgs& args = cmp.args;
  Report report;
  report.command = fmt::format("percept compare {} --variants {} --dataset {}{}", args.pipeline.path, args.variants, args.dataset,
                               args.split == "test" ? "" : " --split " + args.split);
  if (args.by != "condition") report.command += " --by " + args.by;
  if (cmp.scored != ScoredSeconds::kPresent) report.command += " --seconds " + args.seconds;
  if (cmp.several_draws()) report.command += fmt::format(" --seed-offsets {}", fmt::join(cmp.offsets(), ","));
  for (const auto& s : args.pipeline.sets) report.command += " --set " + s;
  report.csv = "metric,variant,condition,recordings,periods,value,difference,lo95,hi95\n";
  report.md = fmt::format("```sh\n{}\n```\n\n{} recording{} of `{}`{}.\n", report.command, cmp.recordings.size(),
                          cmp.recordings.size() == 1 ? "" : "s", (std::filesystem::path(args.dataset) / args.split).string(),
                          cmp.several_draws()
                              ? fmt::format(", each run with {} seed offsets and the runs of a recording pooled", cmp.offsets().size())
                              : std::string());
  return report;
}

// A table of one number per variant and seed offset, over all recordings: how much a result hangs on
// the draw. compare.csv gets the same numbers as condition "all@seed+<offset>".
std::string per_draw_table(const Comparison& cmp, Report& report, const std::string& metric, const std::string& title,
                           const std::function<double(std::size_t v, std::size_t s)>& value_of) {
  if (!cmp.several_draws()) return {};
  std::string t = fmt::format("\n**{}, over all recordings, per seed offset** (spread in percentage points)\n\n| variant |", title);
  for (const std::int64_t o : cmp.offsets()) t += fmt::format(" +{} |", o);
  t += " spread |\n|---|";
  for (std::size_t s = 0; s <= cmp.offsets().size(); ++s) t += "---:|";
  t += "\n";
  for (std::size_t v = 0; v < cmp.variants.size(); ++v) {
    t += fmt::format("| {} |", cmp.variants[v]);
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t s = 0; s < cmp.offsets().size(); ++s) {
      const double x = value_of(v, s);
      lo = std::min(lo, x), hi = std::max(hi, x);
      t += " " + percent(x) + " |";
      report.csv += fmt::format("{},{},all@seed+{},{},,{:.6f},,,\n", metric, cmp.variants[v], cmp.offsets()[s], cmp.recordings.size(), x);
    }
    t += fmt::format(" {:.1f} |\n", 100 * (hi - lo));
  }
  return t;
}

void write_report_files(const Comparison& cmp, const Report& report, const std::string& html, const std::string& listed) {
  write_text_file((cmp.out / "compare.csv").string(), report.csv);
  write_text_file((cmp.out / "compare.md").string(), report.md);
  write_text_file((cmp.out / "report.html").string(), html);
  fmt::print("{}\nwritten to {} ({})\n", report.md, cmp.out.string(), listed);
}

// Runs of a tracking pipeline: CLEAR MOT counts pooled per condition, MOTA with its interval.
int write_tracks_report(const Comparison& cmp, Report report) {
  const auto& variants = cmp.variants;
  const std::size_t n = cmp.recordings.size();
  std::vector<std::vector<ClearMotTotals>> totals(variants.size(), std::vector<ClearMotTotals>(n));
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t v = 0; v < variants.size(); ++v)
      for (std::size_t s = 0; s < cmp.offsets().size(); ++s) totals[v][r].add(*cmp.jobs[cmp.job_index(r, v, s)].tracks);
  std::vector<std::string> columns;
  std::vector<std::vector<std::size_t>> column_members;
  for (const auto& c : cmp.conditions) columns.push_back(cmp.column(c)), column_members.push_back(cmp.members.at(c));
  report.md += tracks_markdown(variants, columns, column_members, totals, cmp.args.resamples, cmp.args.seed, report.csv);
  report.md += per_draw_table(cmp, report, "mota", "MOTA", [&](std::size_t v, std::size_t s) {
    ClearMotTotals t;
    for (std::size_t r = 0; r < n; ++r) t.add(*cmp.jobs[cmp.job_index(r, v, s)].tracks);
    return t.mota();
  });
  // MOTA can fall far below 0 (more errors than objects); the chart starts at 0, the tables say the rest.
  std::vector<std::vector<double>> mota(columns.size(), std::vector<double>(variants.size()));
  for (std::size_t c = 0; c < columns.size(); ++c)
    for (std::size_t v = 0; v < variants.size(); ++v) {
      ClearMotTotals t;
      for (std::size_t r : column_members[c]) t.add(totals[v][r]);
      mota[c][v] = std::isfinite(t.mota()) ? std::max(0.0, t.mota()) : NAN;
    }
  const cv::Mat chart = bar_chart("MOTA (below 0 drawn as 0)", "MOTA", 1.0, columns, variants, mota);
  write_png(chart, cmp.out / "mota.png");
  const std::string& name = cmp.pipeline_name;
  write_report_files(
      cmp, report,
      fmt::format("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>percept compare: {}</title></head><body>\n"
                  "<h1>{}: {}</h1>\n<p><img alt=\"mota.png\" src=\"data:image/png;base64,{}\"></p>\n<pre>{}</pre>\n</body></html>\n",
                  html_escape(name), html_escape(name), html_escape(cmp.args.variants), png_base64(chart), html_escape(report.md)),
      "compare.csv, compare.md, report.html, mota.png");
  return kExitOk;
}

// The estimates' scores: per draw, per recording (its draws pooled), per condition (its recordings
// pooled), and the paired interval of each variant's difference to the first.
class EstimateScores {
 public:
  explicit EstimateScores(const Comparison& cmp) : cmp_(cmp), per_draw_(cmp.jobs.size()) {
    for (std::size_t i = 0; i < cmp.jobs.size(); ++i) per_draw_[i] = summarize(cmp.jobs[i].periods);
    per_recording_.assign(cmp.variants.size(), std::vector<Metrics>(cmp.recordings.size()));
    for (std::size_t r = 0; r < cmp.recordings.size(); ++r)
      for (std::size_t v = 0; v < cmp.variants.size(); ++v)
        for (std::size_t s = 0; s < cmp.offsets().size(); ++s) per_recording_[v][r].add(per_draw_[cmp.job_index(r, v, s)]);
  }
  Metrics draw(std::size_t v, std::size_t s) const {
    Metrics m;
    for (std::size_t r = 0; r < cmp_.recordings.size(); ++r) m.add(per_draw_[cmp_.job_index(r, v, s)]);
    return m;
  }
  Metrics pooled(std::size_t v, const std::string& condition) const {
    Metrics m;
    for (std::size_t r : cmp_.members.at(condition)) m.add(per_recording_[v][r]);
    return m;
  }
  // Over the recordings of the condition; over the periods (each over every draw) of a one-recording one.
  DifferenceInterval interval(const MetricDef& def, std::size_t v, const std::string& condition) const {
    std::vector<PairedUnit> units;
    const auto& recs = cmp_.members.at(condition);
    if (recs.size() >= 2) {
      for (std::size_t r : recs) units.push_back(def.unit(per_recording_[0][r], per_recording_[v][r]));
    } else {
      const auto a = periods_of(recs[0], 0), b = periods_of(recs[0], v);
      for (std::size_t k = 0; k < a.size() && k < b.size(); ++k) units.push_back(def.unit(a[k], b[k]));
    }
    return paired_bootstrap(units, cmp_.args.resamples, cmp_.args.seed);
  }

 private:
  std::vector<Metrics> periods_of(std::size_t r, std::size_t v) const {
    std::vector<const std::vector<ScoredPeriod>*> draws;
    for (std::size_t s = 0; s < cmp_.offsets().size(); ++s) draws.push_back(&cmp_.jobs[cmp_.job_index(r, v, s)].periods);
    return periods_over_draws(draws);
  }

  const Comparison& cmp_;
  std::vector<Metrics> per_draw_;
  std::vector<std::vector<Metrics>> per_recording_;
};

// One table per metric (rows: variants, columns: conditions), into compare.md, compare.csv and HTML.
std::string metric_tables(const Comparison& cmp, const EstimateScores& scores, Report& report) {
  std::string html;
  for (const MetricDef& def : kMetrics) {
    auto show = [&](double v) { return def.percent ? percent(v) : fixed(v); };
    auto show_diff = [&](double v) {
      if (!std::isfinite(v)) return std::string("-");
      return def.percent ? fmt::format("{:+.1f}", 100 * v) : fmt::format("{:+.1f}", v);
    };
    report.md += fmt::format("\n**{}**{}\n\n| variant |", def.title, def.percent ? " (differences in percentage points)" : "");
    html += fmt::format("<h2>{}</h2>\n<table><tr><th>variant</th>", html_escape(def.title));
    for (const auto& c : cmp.conditions) {
      report.md += fmt::format(" {} |", markdown_cell(cmp.column(c)));
      html += fmt::format("<th>{} <small>({} rec.)</small></th>", html_escape(cmp.column(c)), cmp.members.at(c).size());
    }
    report.md += "\n|---|";
    for (std::size_t i = 0; i < cmp.conditions.size(); ++i) report.md += "---:|";
    report.md += "\n";
    html += "</tr>\n";
    for (std::size_t v = 0; v < cmp.variants.size(); ++v) {
      report.md += fmt::format("| {} |", cmp.variants[v]);
      html += fmt::format("<tr><td>{}</td>", html_escape(cmp.variants[v]));
      for (const auto& c : cmp.conditions) {
        const Metrics m = scores.pooled(v, c);
        const double value = (m.*def.value)();
        std::string cell = show(value);
        DifferenceInterval d{NAN, NAN, NAN, 0};
        if (v > 0) {
          d = scores.interval(def, v, c);
          cell += fmt::format(" ({} [{}, {}])", show_diff(d.difference), show_diff(d.lo), show_diff(d.hi));
        }
        report.md += " " + cell + " |";
        html += fmt::format("<td>{}</td>", html_escape(cell));
        auto num = [](double x) { return std::isfinite(x) ? fmt::format("{:.6f}", x) : std::string(); };
        report.csv += fmt::format("{},{},{},{},{},{},{},{},{}\n", def.name, cmp.variants[v], csv_quote(c), cmp.members.at(c).size(),
                                  m.periods, num(value), num(d.difference), num(d.lo), num(d.hi));
      }
      report.md += "\n";
      html += "</tr>\n";
    }
    html += "</table>\n";
  }
  return html;
}

// Variants with a face detector (a detections.csv in their runs) are also scored box by box.
bool face_tables(const Comparison& cmp, Report& report, std::string& html) {
  for (std::size_t v = 0; v < cmp.variants.size(); ++v) {
    FaceScore faces;
    bool scored = false;
    for (std::size_t r = 0; r < cmp.recordings.size(); ++r) {
      const Job& job = cmp.jobs[cmp.job_index(r, v, 0)];
      if (!std::filesystem::exists(job.out / "detections.csv") || !std::filesystem::exists(job.recording / "faces.csv")) continue;
      try {
        faces.add(score_faces(job.out / "detections.csv", job.recording));
      } catch (const std::exception& e) {
        fmt::print(stderr, "error: {}\n", e.what());
        return false;
      }
      scored = true;
    }
    if (!scored) continue;
    const std::string table = fmt::format("`{}` over all recordings. {}", cmp.variants[v], face_score_markdown(faces));
    report.md += "\n" + table;
    html += fmt::format("<h2>Face detections of {}</h2>\n<pre>{}</pre>\n", html_escape(cmp.variants[v]), html_escape(table));
    report.csv += fmt::format("face_recall,{},all,{},{},{:.6f},,,\n", cmp.variants[v], cmp.recordings.size(), faces.frames, faces.recall());
    report.csv +=
        fmt::format("face_precision,{},all,{},{},{:.6f},,,\n", cmp.variants[v], cmp.recordings.size(), faces.frames, faces.precision());
  }
  return true;
}

// Accuracy and MAE per condition and variant, and each variant on the first recording.
std::vector<std::pair<std::string, cv::Mat>> estimate_plots(const Comparison& cmp, const EstimateScores& scores) {
  const auto& variants = cmp.variants;
  std::vector<std::vector<double>> acc(cmp.conditions.size(), std::vector<double>(variants.size())), mae = acc;
  double mae_max = 10;
  for (std::size_t c = 0; c < cmp.conditions.size(); ++c)
    for (std::size_t v = 0; v < variants.size(); ++v) {
      const Metrics m = scores.pooled(v, cmp.conditions[c]);
      acc[c][v] = m.accuracy_10();
      mae[c][v] = m.mae_deg();
      if (std::isfinite(mae[c][v])) mae_max = std::max(mae_max, mae[c][v]);
    }
  std::vector<std::string> columns;
  for (const auto& c : cmp.conditions) columns.push_back(cmp.column(c));
  std::vector<std::pair<std::string, cv::Mat>> plots{
      {"accuracy.png", bar_chart("accuracy within 10 deg", "fraction", 1.0, columns, variants, acc)},
      {"mae.png", bar_chart("mean absolute error", "deg", std::ceil(mae_max / 10) * 10, columns, variants, mae)}};
  for (std::size_t v = 0; v < variants.size(); ++v)
    plots.emplace_back(fmt::format("estimate_vs_truth_{}.png", variants[v]),
                       estimate_vs_truth_plot(cmp.jobs[cmp.job_index(0, v, 0)].periods,
                                              variants[v] + " on " + cmp.recordings.front().filename().string()));
  return plots;
}

int write_estimates_report(const Comparison& cmp, Report report) {
  report.md.pop_back();  // the estimates' tables say more of the recordings first
  report.md.pop_back();
  report.md += fmt::format(
      "; differences are to `{}` with paired bootstrap 95% intervals ({} resamples over the recordings of each condition, "
      "over its seconds when it has one){}.\n",
      cmp.variants[0], cmp.args.resamples, cmp.scored == ScoredSeconds::kPresent ? "" : "; " + scored_seconds_note(cmp.scored));
  const EstimateScores scores(cmp);
  std::string tables = metric_tables(cmp, scores, report);
  report.md += per_draw_table(cmp, report, kMetrics[0].name, kMetrics[0].title,
                              [&](std::size_t v, std::size_t s) { return (scores.draw(v, s).*kMetrics[0].value)(); });
  if (!face_tables(cmp, report, tables)) return kExitInvalid;
  const std::string& name = cmp.pipeline_name;
  std::string html = fmt::format(
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>percept compare: "
      "{}</title>\n<style>body{{font-family:sans-serif;margin:2em}}"
      "table{{border-collapse:collapse;margin-bottom:1.5em}}td,th{{border:1px solid #ccc;padding:4px 8px;text-align:right}}"
      "td:first-child,th:first-child{{text-align:left}}pre{{background:#f4f4f4;padding:8px}}</style></head><body>\n<h1>{}: "
      "{}</h1>\n<pre>{}</pre>\n"
      "<p>{} recordings of {}; cells: value (difference to <b>{}</b> [paired bootstrap 95% interval], percentage points for "
      "rates).</p>\n{}",
      html_escape(name), html_escape(name), html_escape(cmp.args.variants), html_escape(report.command), cmp.recordings.size(),
      html_escape((std::filesystem::path(cmp.args.dataset) / cmp.args.split).string()), html_escape(cmp.variants[0]), tables);
  for (const auto& [file, image] : estimate_plots(cmp, scores)) {
    write_png(image, cmp.out / file);
    html += fmt::format("<p><img alt=\"{}\" src=\"data:image/png;base64,{}\"></p>\n", file, png_base64(image));
  }
  html += "</body></html>\n";
  write_report_files(cmp, report, html, "compare.csv, compare.md, report.html");
  return kExitOk;
}

}  // namespace

int compare_variants(const CompareArgs& args) {
  Comparison cmp(args);
  if (!check_request(cmp) || !sets_leave_the_recording_alone(args.pipeline.sets, "compare")) return kExitInvalid;
  const auto recordings = dataset_recordings(args.dataset, args.split);
  if (!recordings) return kExitInvalid;
  cmp.recordings = *recordings;
  cmp.out = args.pipeline.out.empty() ? std::filesystem::path("out") / ("compare-" + cmp.pipeline_name)
                                      : std::filesystem::path(args.pipeline.out);
  if (std::error_code ec; std::filesystem::create_directories(cmp.out / "runs", ec), ec) {
    fmt::print(stderr, "error: cannot create the output folder '{}': {}\n  fix: give --out a folder you can write\n",
               (cmp.out / "runs").string(), ec.message());
    return kExitInvalid;
  }
  if (!every_variant_builds(cmp) || !group_by_condition(cmp)) return kExitInvalid;
  plan_jobs(cmp);
  if (const int code = run_jobs(cmp); code != kExitOk) return code;

  const auto tracked = [](const Job& j) { return j.tracks.has_value(); };
  if (std::all_of(cmp.jobs.begin(), cmp.jobs.end(), tracked)) return write_tracks_report(cmp, report_head(cmp));
  if (std::any_of(cmp.jobs.begin(), cmp.jobs.end(), tracked)) {
    fmt::print(stderr, "error: some runs wrote estimates.csv and others only clear_mot.json: compare variants of one kind\n");
    return kExitInvalid;
  }
  return write_estimates_report(cmp, report_head(cmp));
}

}  // namespace percept::cli
