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

}  // namespace

int compare_variants(const CompareArgs& args) {
  ScoredSeconds scored = ScoredSeconds::kPresent;
  try {
    scored = parse_scored_seconds(args.seconds);
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitInvalid;
  }
  if (std::set<std::int64_t>(args.seed_offsets.begin(), args.seed_offsets.end()).size() != args.seed_offsets.size()) {
    fmt::print(stderr, "error: --seed-offsets {} names an offset twice; give each once, e.g. --seed-offsets 0,10,20\n",
               fmt::join(args.seed_offsets, ","));
    return kExitInvalid;
  }
  const std::vector<std::string> variants = split_names(args.variants);
  if (variants.empty()) {
    fmt::print(stderr, "error: --variants names no variant; give a comma-separated list, e.g. --variants bayes_av,audio_only\n");
    return kExitInvalid;
  }
  if (std::set<std::string>(variants.begin(), variants.end()).size() != variants.size()) {
    fmt::print(stderr, "error: --variants {} names a variant twice (its runs would share one folder); give each once\n", args.variants);
    return kExitInvalid;
  }
  std::set<std::string> defined{"base"};
  std::string pipeline_name;
  try {
    const PipelineFile header = read_pipeline_header(args.pipeline.path);
    pipeline_name = header.name;
    for (const auto& v : header.variants) defined.insert(v.name);
  } catch (const InvalidPipeline& e) {
    fmt::print(stderr, "{}", e.diagnostics().format());
    return kExitInvalid;
  }
  for (const auto& v : variants) {
    std::string rest = v;
    for (auto& c : rest) c = c == '+' ? ',' : c;  // a+b composes variants
    for (const auto& name : split_names(rest))
      if (!defined.count(name)) {
        const std::vector<std::string> names(defined.begin(), defined.end());
        const std::string hint = did_you_mean(name, names);
        fmt::print(stderr, "error: unknown variant '{}' of {}{}\n  fix: variants of this pipeline: {}\n", name, args.pipeline.path,
                   hint.empty() ? "" : "; " + hint, fmt::join(names, ", "));
        return kExitInvalid;
      }
  }
  const auto recordings = dataset_recordings(args.dataset, args.split);
  if (!recordings) return kExitInvalid;
  const std::filesystem::path out =
      args.pipeline.out.empty() ? std::filesystem::path("out") / ("compare-" + pipeline_name) : std::filesystem::path(args.pipeline.out);
  if (std::error_code ec; std::filesystem::create_directories(out / "runs", ec), ec) {
    fmt::print(stderr, "error: cannot create the output folder '{}': {}\n  fix: give --out a folder you can write\n",
               (out / "runs").string(), ec.message());
    return kExitInvalid;
  }

  // Every variant must build before anything runs (every problem of every variant at once).
  bool valid = true;
  for (const auto& v : variants) {
    PipelineArgs check = args.pipeline;
    check.variant = v;
    check.out = (out / "runs" / v).string();
    check.sets.push_back("input=" + recordings->front().string());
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
          v, args.pipeline.path);
      valid = false;
    }
  }
  if (!valid) return kExitInvalid;

  // Conditions, in order of first appearance ("all" first), and the recordings of each; only the
  // keys asked for make columns (every key of conditions.json would repeat each recording many
  // times). Read before anything runs, so that a --by typo costs no runs.
  std::set<std::string> keys;
  for (const auto& k : split_names(args.by)) keys.insert(k);
  auto grouped_by = [&](const std::string& label) { return keys.count("*") || keys.count(label.substr(0, label.find('='))); };
  std::vector<std::string> conditions;
  std::map<std::string, std::vector<std::size_t>> members;  // condition -> recording indices
  std::set<std::string> available;                          // the keys the recordings' conditions.json have
  for (std::size_t r = 0; r < recordings->size(); ++r) {
    std::vector<std::string> labels;
    try {
      labels = condition_labels((*recordings)[r]);
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: {}\n", e.what());
      return kExitInvalid;
    }
    for (const auto& l : labels) {
      if (l != "all") available.insert(l.substr(0, l.find('=')));
      if (l != "all" && !grouped_by(l)) continue;
      if (!members.count(l)) conditions.push_back(l);
      members[l].push_back(r);
    }
  }
  for (const auto& k : keys) {
    if (k == "*" || available.count(k)) continue;
    const std::string listed = available.empty() ? "none" : fmt::format("{}", fmt::join(available, ", "));
    if (args.by != "condition") {
      fmt::print(stderr, "error: --by {}: no recording's conditions.json has the key '{}'\n  fix: keys there: {} (or * for all)\n", args.by,
                 k, listed);
      return kExitInvalid;
    }
    fmt::print(stderr,
               "note: the recordings' conditions.json have no key 'condition', so only 'all' is a column; --by KEY groups by one of: {}\n",
               listed);
  }
  // jobs[job_index(r, v, s)]: variant v on recording r with the s-th seed offset.
  const std::vector<std::int64_t>& offsets = args.seed_offsets;
  const bool several_draws = offsets.size() > 1 || offsets.front() != 0;
  auto job_index = [&](std::size_t r, std::size_t v, std::size_t s) { return (r * variants.size() + v) * offsets.size() + s; };
  std::vector<Job> jobs;
  for (const auto& rec : *recordings)
    for (const auto& v : variants)
      for (const std::int64_t o : offsets) {
        const auto dir = several_draws ? out / "runs" / v / fmt::format("seed+{}", o) / rec.filename() : out / "runs" / v / rec.filename();
        jobs.push_back(Job{v, o, rec, dir, -1, {}, {}, {}});
      }
  std::atomic<std::size_t> next{0};
  std::mutex print;
  std::size_t done = 0;
  g_interrupted = 0;
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  auto worker = [&] {
    for (std::size_t i; !g_interrupted && (i = next++) < jobs.size();) {
      Job& job = jobs[i];
      if (std::error_code ec; std::filesystem::create_directories(job.out, ec), ec) {
        job.error = fmt::format("cannot create the run folder '{}': {}", job.out.string(), ec.message());
        continue;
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
                                    "1",
                                    "--set"};
      // The --set values follow one "--set", which takes all that come after it.
      argv.insert(argv.end(), sets.begin(), sets.end());
      auto score = [&] {
        job.error.clear();
        try {
          if (!std::filesystem::exists(job.out / "estimates.csv") && std::filesystem::exists(job.out / "clear_mot.json"))
            job.tracks = read_clear_mot_json(job.out / "clear_mot.json");
          else
            job.periods = score_run(read_estimates_csv(job.out / "estimates.csv"), job.recording / "truth.csv", seconds_to_ns(args.period),
                                    scored, job.out / "estimates.csv");
        } catch (const std::exception& e) {
          job.error = e.what();
        }
      };
      bool reused =
          args.resume && completed_run(job.out / "summary.json", job.variant, job.seed_offset, run_request_json(sets, args.pipeline.path));
      if (reused) score();
      if (reused && !job.error.empty()) reused = false;  // its outputs were damaged since: run it again
      if (!reused) {
        job.code = spawn_and_wait(argv, job.out / "run.log");
        if (job.code == 0) score();
      } else {
        job.code = 0;
      }
      std::lock_guard lock(print);
      ++done;
      fmt::print(stderr, "[{}/{}] {}{} on {}: {}\n", done, jobs.size(), job.variant,
                 several_draws ? fmt::format(" (seed +{})", job.seed_offset) : "", job.recording.filename().string(),
                 job.code == 130 && g_interrupted ? std::string("interrupted")
                 : job.code != 0                  ? fmt::format("failed (exit {}; see {})", job.code, (job.out / "run.log").string())
                 : job.error.empty()              ? (reused ? "ok (kept from an earlier run)" : "ok")
                                                  : job.error);
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::max(1, args.jobs); ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (g_interrupted) {
    fmt::print(stderr, "interrupted after {} of {} runs; nothing was compared. To go on, run the same command with --resume{}\n", done,
               jobs.size(), args.pipeline.out.empty() ? fmt::format(" (the runs are in {})", out.string()) : "");
    return 130;
  }
  for (const auto& job : jobs)
    if (job.code != 0 || !job.error.empty()) {
      fmt::print(stderr, "error: {} run(s) failed; nothing was compared\n",
                 std::count_if(jobs.begin(), jobs.end(), [](const Job& j) { return j.code != 0 || !j.error.empty(); }));
      return kExitFailure;
    }

  std::string command = fmt::format("percept compare {} --variants {} --dataset {}{}", args.pipeline.path, args.variants, args.dataset,
                                    args.split == "test" ? "" : " --split " + args.split);
  if (args.by != "condition") command += " --by " + args.by;
  if (scored != ScoredSeconds::kPresent) command += " --seconds " + args.seconds;
  if (several_draws) command += fmt::format(" --seed-offsets {}", fmt::join(offsets, ","));
  for (const auto& s : args.pipeline.sets) command += " --set " + s;
  // With one key the columns read better as its values alone.
  auto column = [&](const std::string& c) { return keys.size() == 1 && !keys.count("*") && c != "all" ? c.substr(c.find('=') + 1) : c; };
  std::string csv = "metric,variant,condition,recordings,periods,value,difference,lo95,hi95\n";
  std::string md = fmt::format(
      "```sh\n{}\n```\n\n{} recording{} of `{}`{}.\n", command, recordings->size(), recordings->size() == 1 ? "" : "s",
      (std::filesystem::path(args.dataset) / args.split).string(),
      several_draws ? fmt::format(", each run with {} seed offsets and the runs of a recording pooled", offsets.size()) : std::string());
  // A table of one number per variant and seed offset, over all recordings: how much a result hangs on the draw.
  // compare.csv gets the same numbers as condition "all@seed+<offset>".
  auto per_draw_table = [&](const std::string& metric, const std::string& title, auto&& value_of) {
    if (!several_draws) return std::string();
    std::string t = fmt::format("\n**{}, over all recordings, per seed offset** (spread in percentage points)\n\n| variant |", title);
    for (const std::int64_t o : offsets) t += fmt::format(" +{} |", o);
    t += " spread |\n|---|";
    for (std::size_t s = 0; s <= offsets.size(); ++s) t += "---:|";
    t += "\n";
    for (std::size_t v = 0; v < variants.size(); ++v) {
      t += fmt::format("| {} |", variants[v]);
      double lo = INFINITY, hi = -INFINITY;
      for (std::size_t s = 0; s < offsets.size(); ++s) {
        const double x = value_of(v, s);
        lo = std::min(lo, x), hi = std::max(hi, x);
        t += " " + percent(x) + " |";
        csv += fmt::format("{},{},all@seed+{},{},,{:.6f},,,\n", metric, variants[v], offsets[s], recordings->size(), x);
      }
      t += fmt::format(" {:.1f} |\n", 100 * (hi - lo));
    }
    return t;
  };

  if (std::all_of(jobs.begin(), jobs.end(), [](const Job& j) { return j.tracks.has_value(); })) {
    std::vector<std::vector<ClearMotTotals>> totals(variants.size(), std::vector<ClearMotTotals>(recordings->size()));
    for (std::size_t r = 0; r < recordings->size(); ++r)
      for (std::size_t v = 0; v < variants.size(); ++v)
        for (std::size_t s = 0; s < offsets.size(); ++s) totals[v][r].add(*jobs[job_index(r, v, s)].tracks);
    std::vector<std::string> columns;
    std::vector<std::vector<std::size_t>> column_members;
    for (const auto& c : conditions) columns.push_back(column(c)), column_members.push_back(members[c]);
    md += tracks_markdown(variants, columns, column_members, totals, args.resamples, args.seed, csv);
    md += per_draw_table("mota", "MOTA", [&](std::size_t v, std::size_t s) {
      ClearMotTotals t;
      for (std::size_t r = 0; r < recordings->size(); ++r) t.add(*jobs[job_index(r, v, s)].tracks);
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
    write_png(chart, out / "mota.png");
    write_text_file((out / "compare.csv").string(), csv);
    write_text_file((out / "compare.md").string(), md);
    write_text_file(
        (out / "report.html").string(),
        fmt::format("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>percept compare: {}</title></head><body>\n"
                    "<h1>{}: {}</h1>\n<p><img alt=\"mota.png\" src=\"data:image/png;base64,{}\"></p>\n<pre>{}</pre>\n</body></html>\n",
                    html_escape(pipeline_name), html_escape(pipeline_name), html_escape(args.variants), png_base64(chart),
                    html_escape(md)));
    fmt::print("{}\nwritten to {} (compare.csv, compare.md, report.html, mota.png)\n", md, out.string());
    return kExitOk;
  }
  if (std::any_of(jobs.begin(), jobs.end(), [](const Job& j) { return j.tracks.has_value(); })) {
    fmt::print(stderr, "error: some runs wrote estimates.csv and others only clear_mot.json: compare variants of one kind\n");
    return kExitInvalid;
  }
  md.pop_back();  // the estimates' tables say more of the recordings first
  md.pop_back();
  md += fmt::format(
      "; differences are to `{}` with paired bootstrap 95% intervals ({} resamples over the recordings of each condition, "
      "over its seconds when it has one){}.\n",
      variants[0], args.resamples, scored == ScoredSeconds::kPresent ? "" : "; " + scored_seconds_note(scored));

  // per_draw[job_index(r, v, s)]: one run scored once; per_recording[v][r]: its draws pooled.
  std::vector<Metrics> per_draw(jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) per_draw[i] = summarize(jobs[i].periods);
  std::vector<std::vector<Metrics>> per_recording(variants.size(), std::vector<Metrics>(recordings->size()));
  for (std::size_t r = 0; r < recordings->size(); ++r)
    for (std::size_t v = 0; v < variants.size(); ++v)
      for (std::size_t s = 0; s < offsets.size(); ++s) per_recording[v][r].add(per_draw[job_index(r, v, s)]);
  // The units of a one-recording condition: its periods, each over every draw.
  auto periods_of = [&](std::size_t r, std::size_t v) {
    std::vector<const std::vector<ScoredPeriod>*> draws;
    for (std::size_t s = 0; s < offsets.size(); ++s) draws.push_back(&jobs[job_index(r, v, s)].periods);
    return periods_over_draws(draws);
  };
  auto pooled = [&](std::size_t v, const std::string& c) {
    Metrics m;
    for (std::size_t r : members[c]) m.add(per_recording[v][r]);
    return m;
  };
  auto interval = [&](const MetricDef& def, std::size_t v, const std::string& c) {
    std::vector<PairedUnit> units;
    const auto& recs = members[c];
    if (recs.size() >= 2) {
      for (std::size_t r : recs) units.push_back(def.unit(per_recording[0][r], per_recording[v][r]));
    } else {
      const auto a = periods_of(recs[0], 0);
      const auto b = periods_of(recs[0], v);
      for (std::size_t k = 0; k < a.size() && k < b.size(); ++k) units.push_back(def.unit(a[k], b[k]));
    }
    return paired_bootstrap(units, args.resamples, args.seed);
  };

  std::string html_tables;
  for (const MetricDef& def : kMetrics) {
    auto show = [&](double v) { return def.percent ? percent(v) : fixed(v); };
    auto show_diff = [&](double v) {
      if (!std::isfinite(v)) return std::string("-");
      return def.percent ? fmt::format("{:+.1f}", 100 * v) : fmt::format("{:+.1f}", v);
    };
    md += fmt::format("\n**{}**{}\n\n| variant |", def.title, def.percent ? " (differences in percentage points)" : "");
    html_tables += fmt::format("<h2>{}</h2>\n<table><tr><th>variant</th>", html_escape(def.title));
    for (const auto& c : conditions) {
      md += fmt::format(" {} |", markdown_cell(column(c)));
      html_tables += fmt::format("<th>{} <small>({} rec.)</small></th>", html_escape(column(c)), members[c].size());
    }
    md += "\n|---|";
    for (std::size_t i = 0; i < conditions.size(); ++i) md += "---:|";
    md += "\n";
    html_tables += "</tr>\n";
    for (std::size_t v = 0; v < variants.size(); ++v) {
      md += fmt::format("| {} |", variants[v]);
      html_tables += fmt::format("<tr><td>{}</td>", html_escape(variants[v]));
      for (const auto& c : conditions) {
        const Metrics m = pooled(v, c);
        const double value = (m.*def.value)();
        std::string cell = show(value);
        DifferenceInterval d{NAN, NAN, NAN, 0};
        if (v > 0) {
          d = interval(def, v, c);
          cell += fmt::format(" ({} [{}, {}])", show_diff(d.difference), show_diff(d.lo), show_diff(d.hi));
        }
        md += " " + cell + " |";
        html_tables += fmt::format("<td>{}</td>", html_escape(cell));
        auto num = [](double x) { return std::isfinite(x) ? fmt::format("{:.6f}", x) : std::string(); };
        csv += fmt::format("{},{},{},{},{},{},{},{},{}\n", def.name, variants[v], csv_field(c), members[c].size(), m.periods, num(value),
                           num(d.difference), num(d.lo), num(d.hi));
      }
      md += "\n";
      html_tables += "</tr>\n";
    }
    html_tables += "</table>\n";
  }
  md += per_draw_table(kMetrics[0].name, kMetrics[0].title, [&](std::size_t v, std::size_t s) {
    Metrics m;
    for (std::size_t r = 0; r < recordings->size(); ++r) m.add(per_draw[job_index(r, v, s)]);
    return (m.*kMetrics[0].value)();
  });
  // Variants with a face detector (a detections.csv in their runs) are also scored box by box.
  for (std::size_t v = 0; v < variants.size(); ++v) {
    FaceScore faces;
    bool scored = false;
    for (std::size_t r = 0; r < recordings->size(); ++r) {
      const Job& job = jobs[job_index(r, v, 0)];
      if (!std::filesystem::exists(job.out / "detections.csv") || !std::filesystem::exists(job.recording / "faces.csv")) continue;
      try {
        faces.add(score_faces(job.out / "detections.csv", job.recording));
      } catch (const std::exception& e) {
        fmt::print(stderr, "error: {}\n", e.what());
        return kExitInvalid;
      }
      scored = true;
    }
    if (!scored) continue;
    const std::string table = fmt::format("`{}` over all recordings. {}", variants[v], face_score_markdown(faces));
    md += "\n" + table;
    html_tables += fmt::format("<h2>Face detections of {}</h2>\n<pre>{}</pre>\n", html_escape(variants[v]), html_escape(table));
    csv += fmt::format("face_recall,{},all,{},{},{:.6f},,,\n", variants[v], recordings->size(), faces.frames, faces.recall());
    csv += fmt::format("face_precision,{},all,{},{},{:.6f},,,\n", variants[v], recordings->size(), faces.frames, faces.precision());
  }

  // Plots: accuracy and MAE per condition and variant, and each variant on the first recording.
  std::vector<std::vector<double>> acc(conditions.size(), std::vector<double>(variants.size())), mae = acc;
  double mae_max = 10;
  for (std::size_t c = 0; c < conditions.size(); ++c)
    for (std::size_t v = 0; v < variants.size(); ++v) {
      const Metrics m = pooled(v, conditions[c]);
      acc[c][v] = m.accuracy_10();
      mae[c][v] = m.mae_deg();
      if (std::isfinite(mae[c][v])) mae_max = std::max(mae_max, mae[c][v]);
    }
  std::vector<std::string> columns;
  for (const auto& c : conditions) columns.push_back(column(c));
  std::vector<std::pair<std::string, cv::Mat>> plots{
      {"accuracy.png", bar_chart("accuracy within 10 deg", "fraction", 1.0, columns, variants, acc)},
      {"mae.png", bar_chart("mean absolute error", "deg", std::ceil(mae_max / 10) * 10, columns, variants, mae)}};
  for (std::size_t v = 0; v < variants.size(); ++v)
    plots.emplace_back(
        fmt::format("estimate_vs_truth_{}.png", variants[v]),
        estimate_vs_truth_plot(jobs[job_index(0, v, 0)].periods, variants[v] + " on " + recordings->front().filename().string()));
  std::string html = fmt::format(
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>percept compare: "
      "{}</title>\n<style>body{{font-family:sans-serif;margin:2em}}"
      "table{{border-collapse:collapse;margin-bottom:1.5em}}td,th{{border:1px solid #ccc;padding:4px 8px;text-align:right}}"
      "td:first-child,th:first-child{{text-align:left}}pre{{background:#f4f4f4;padding:8px}}</style></head><body>\n<h1>{}: "
      "{}</h1>\n<pre>{}</pre>\n"
      "<p>{} recordings of {}; cells: value (difference to <b>{}</b> [paired bootstrap 95% interval], percentage points for "
      "rates).</p>\n{}",
      html_escape(pipeline_name), html_escape(pipeline_name), html_escape(args.variants), html_escape(command), recordings->size(),
      html_escape((std::filesystem::path(args.dataset) / args.split).string()), html_escape(variants[0]), html_tables);
  for (const auto& [name, image] : plots) {
    write_png(image, out / name);
    html += fmt::format("<p><img alt=\"{}\" src=\"data:image/png;base64,{}\"></p>\n", name, png_base64(image));
  }
  html += "</body></html>\n";
  write_text_file((out / "compare.csv").string(), csv);
  write_text_file((out / "compare.md").string(), md);
  write_text_file((out / "report.html").string(), html);
  fmt::print("{}\nwritten to {} (compare.csv, compare.md, report.html)\n", md, out.string());
  return kExitOk;
}

}  // namespace percept::cli
