// `percept run`: loads, validates and runs a pipeline; progress on stderr, a per-node table at the
// end and summary.json in the output folder. SIGINT/SIGTERM/SIGHUP stop the sources (on files each
// reads on to where the furthest had got, so all streams end at one time) and let the graph drain so
// every sink closes its files; summary.json says "interrupted": true. The exit code is then 130 on
// files (the outputs are complete up to the stop, not the whole run's) and 0 with --live (a stop is
// how a live pipeline ends). A second signal more than a second later aborts at once (exit 130).
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "commands.hpp"
#include "percept/output_file.hpp"
#include "percept/runtime/executor.hpp"
#include "percept/runtime/graph.hpp"
#include "percept/text_quoting.hpp"
#include "revision.hpp"

namespace percept::cli {

namespace {

// Read by the signal handler on whichever thread takes the signal.
std::atomic<Executor*> g_executor{nullptr};
volatile std::sig_atomic_t g_stopping = 0;
timespec g_first_signal{};

// One Ctrl-C often arrives twice: `timeout`, a shell or a launcher signals both the process and its
// group. A repeat within a second is that same request; a later one is the user insisting, and
// aborts without waiting for the graph to drain (outputs may then end mid-line).
void on_signal(int) {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);  // async-signal-safe
  if (g_stopping != 0) {
    const double since =
        static_cast<double>(now.tv_sec - g_first_signal.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec - g_first_signal.tv_nsec);
    if (since > 1.0) _exit(130);
    return;
  }
  g_first_signal = now;
  g_stopping = 1;
  static constexpr char kNotice[] = "\nstopping: the nodes are closing their outputs (a second Ctrl-C aborts at once)\n";
  [[maybe_unused]] const auto written = write(STDERR_FILENO, kNotice, sizeof kNotice - 1);  // async-signal-safe
  if (Executor* executor = g_executor.load()) executor->request_stop();
}

class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO) == 1) {}
  void update(double fraction) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (tty_ && since > 0.1) {
      const int width = 40, filled = static_cast<int>(fraction * width);
      fmt::print(stderr, "\r[{}{}] {:5.1f}%", std::string(static_cast<std::size_t>(filled), '#'),
                 std::string(static_cast<std::size_t>(width - filled), ' '), 100.0 * fraction);
      last_ = now;
      drawn_ = true;
    } else if (!tty_ && since > 5.0) {
      fmt::print(stderr, "progress: {:.1f}%\n", 100.0 * fraction);
      last_ = now;
    }
  }
  void finish() {
    if (drawn_) fmt::print(stderr, "\n");
  }

 private:
  bool quiet_, tty_, drawn_ = false;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

double latency_mean_ms(const NodeStats& n) {
  return n.latency_samples ? 1e3 * n.latency_total_seconds / static_cast<double>(n.latency_samples) : 0.0;
}

// `file` relative to `folder` when it lies inside it, else empty; both resolved through symbolic links,
// so an --out given as a link still holds its files.
std::filesystem::path relative_within(const std::filesystem::path& file, const std::filesystem::path& folder) {
  std::error_code ec;
  const auto f = std::filesystem::weakly_canonical(std::filesystem::absolute(file), ec);
  auto d = std::filesystem::weakly_canonical(std::filesystem::absolute(folder), ec);
  if (!d.has_filename()) d = d.parent_path();  // "out/" ends in an empty element
  const auto [in_folder, in_file] = std::mismatch(d.begin(), d.end(), f.begin(), f.end());
  if (in_folder != d.end() || in_file == f.end()) return {};
  std::filesystem::path rest;
  for (auto it = in_file; it != f.end(); ++it) rest /= *it;
  return rest;
}

// A file the nodes' path parameters name (devices left out): `path` is relative to the output folder
// when inside it, so the folder can be moved, and absolute outside it. `given` is the value as the user
// wrote it (files_written_by's is normalized as text, and "link/.." is not where the system goes).
struct RunOutput {
  std::string node, param, given;
  std::filesystem::path path;
  bool inside = false;
};

std::vector<RunOutput> files_of_run(const Graph& graph, const std::filesystem::path& out_dir) {
  std::vector<RunOutput> files;
  for (const GraphNode& node : graph.nodes)
    for (const auto& [param, file] : files_written_by(node)) {
      if (file.starts_with("/dev/")) continue;
      RunOutput o{node.name, param, std::get<std::string>(node.params.value(param)), {}, false};
      o.path = relative_within(o.given, out_dir);
      o.inside = !o.path.empty();
      std::error_code ec;
      if (!o.inside) o.path = std::filesystem::weakly_canonical(std::filesystem::absolute(o.given), ec);
      files.push_back(std::move(o));
    }
  return files;
}

// What every summary.json opens with: which pipeline, variant, draw, request and code ran, and the
// files its nodes write (a tool reading the folder need not know the pipeline's sinks).
std::string summary_head(const PreparedPipeline& p, const PipelineArgs& args) {
  std::string outputs;
  for (const RunOutput& o : files_of_run(p.graph, p.loaded.variables.at("out")))
    outputs += fmt::format("{}\n    {{\"node\": {}, \"param\": {}, \"path\": {}}}", outputs.empty() ? "" : ",", json_quote(o.node),
                           json_quote(o.param), json_quote(o.path.string()));
  return "{\n  \"pipeline\": " + json_quote(p.loaded.file.name) + ",\n  \"file\": " + json_quote(p.loaded.file.path.string()) +
         ",\n  \"variant\": " + json_quote(args.variant.empty() ? "base" : args.variant) +
         ",\n  \"seed_offset\": " + std::to_string(args.seed_offset) + ",\n  \"request\": " + run_request_json(args.sets, args.path) +
         ",\n  \"revision\": " + json_quote(code_revision()) + ",\n  \"outputs\": [" + outputs + (outputs.empty() ? "]" : "\n  ]");
}

// A sink given a bare file name writes into the working directory, not into --out: the run's last
// line names such files beside the folder rather than let "outputs in <out>" mislead.
std::vector<std::string> outputs_elsewhere(const Graph& graph, const std::filesystem::path& out_dir) {
  std::vector<std::string> elsewhere;
  for (const RunOutput& o : files_of_run(graph, out_dir))
    if (!o.inside) elsewhere.push_back(o.given);
  return elsewhere;
}

void write_summary(const std::filesystem::path& file, const PreparedPipeline& p, const PipelineArgs& args, const RunSummary& s) {
  std::ostringstream out;
  out << summary_head(p, args) << ",\n  \"interrupted\": " << (s.interrupted ? "true" : "false")
      << ",\n  \"wall_seconds\": " << fmt::format("{:.6f}", s.wall_seconds) << ",\n  \"variables\": {";
  bool first = true;
  for (const auto& [k, v] : p.loaded.variables) {
    out << (first ? "" : ",") << "\n    " << json_quote(k) << ": " << json_quote(v);
    first = false;
  }
  out << "\n  },\n  \"nodes\": [";
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    const auto& n = s.nodes[i];
    out << (i ? "," : "") << "\n    {\"name\": " << json_quote(n.name) << ", \"type\": " << json_quote(n.type)
        << ", \"packets_in\": " << n.packets_in << ", \"packets_out\": " << n.packets_out << ", \"calls\": " << n.calls
        << fmt::format(", \"mean_ms\": {:.6f}, \"max_ms\": {:.6f}, \"latency_mean_ms\": {:.6f}, \"latency_max_ms\": {:.6f}}}",
                       n.calls ? 1e3 * n.total_seconds / static_cast<double>(n.calls) : 0.0, 1e3 * n.max_seconds, latency_mean_ms(n),
                       1e3 * n.latency_max_seconds);
  }
  out << "\n  ],\n  \"edges\": [";
  for (std::size_t i = 0; i < s.edges.size(); ++i) {
    const auto& e = s.edges[i];
    out << (i ? "," : "") << "\n    {\"from\": " << json_quote(e.from) << ", \"to\": " << json_quote(e.to)
        << ", \"capacity\": " << e.capacity << ", \"policy\": " << json_quote(e.policy) << ", \"drops\": " << e.drops
        << ", \"max_queued\": " << e.max_queued << "}";
  }
  out << "\n  ]\n}\n";
  write_text_file(file.string(), out.str());
}

// A failed run's summary says what failed, and has no "interrupted" key, so `compare --resume` never
// takes it for a finished run.
void write_failure_summary(const std::filesystem::path& file, const PreparedPipeline& p, const PipelineArgs& args,
                           const std::string& error) {
  write_text_file(file.string(), summary_head(p, args) + ",\n  \"failed\": true,\n  \"error\": " + json_quote(error) + "\n}\n");
}

// Files of an earlier run (another variant, say) that this one will not overwrite would sit beside
// its outputs as if they were this run's (`percept eval` scores a detections.csv it finds): say so.
// They are not deleted: the folder may hold the user's own files.
void warn_about_earlier_outputs(const Graph& graph, const std::filesystem::path& out_dir) {
  std::set<std::filesystem::path> written;
  for (const GraphNode& node : graph.nodes)
    for (const auto& [param, file] : files_written_by(node)) written.insert(std::filesystem::path(file).lexically_normal());
  static const std::set<std::string> kRunFiles{"summary.json", "run.log"};
  std::vector<std::string> earlier;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(out_dir, ec)) {
    static const std::set<std::string> kOutputKinds{".csv", ".jsonl", ".json", ".txt", ".mp4", ".avi", ".png", ".prec", ".yaml"};
    const auto& path = entry.path();
    if (!entry.is_regular_file() || kRunFiles.count(path.filename().string()) || !kOutputKinds.count(path.extension().string())) continue;
    // Beside its file a node may write images of its own, <stem>_*.png (an overlay's stills, a
    // trainer's heat maps); any other file under a longer name is another node's (histograms_visual.csv
    // beside histograms.csv).
    const auto normal = path.lexically_normal();
    const bool ours = std::any_of(written.begin(), written.end(), [&](const std::filesystem::path& w) {
      if (w.parent_path() != normal.parent_path()) return false;
      return normal == w || (normal.extension() == ".png" && normal.filename().string().starts_with(w.stem().string() + "_"));
    });
    if (!ours) earlier.push_back(path.filename().string());
  }
  std::sort(earlier.begin(), earlier.end());
  if (!earlier.empty())
    fmt::print(stderr,
               "warning: {} holds files this run does not write, left from an earlier one: {}; use another --out to keep runs apart\n",
               out_dir.string(), fmt::join(earlier, ", "));
}

}  // namespace

std::string run_request_json(const std::vector<std::string>& sets, const std::filesystem::path& pipeline) {
  std::ifstream in(pipeline, std::ios::binary);
  std::uint64_t hash = 14695981039346656037ull;
  for (char c; in.get(c);) hash = (hash ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  std::string list;
  for (const auto& s : sets) list += (list.empty() ? "" : ", ") + json_quote(s);
  return fmt::format("{{\"sets\": [{}], \"pipeline_fnv1a\": \"{:016x}\"}}", list, hash);
}

int run_pipeline(const RunArgs& args) {
  PreparedPipeline p;
  int code = kExitOk;
  if (!prepare(args.pipeline, p, code)) return code;
  const std::filesystem::path out_dir = p.loaded.variables.at("out");
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    fmt::print(stderr, "error: cannot create the output folder '{}': {}\n", out_dir.string(), ec.message());
    return kExitInvalid;
  }

  std::filesystem::remove(out_dir / "summary.json", ec);  // an earlier run's summary must not outlive this run
  warn_about_earlier_outputs(p.graph, out_dir);
  const std::vector<std::string> elsewhere = outputs_elsewhere(p.graph, out_dir);

  Progress progress(args.quiet);
  ExecutorOptions options;
  options.threads = args.threads;
  options.live = args.live;
  options.rate = args.rate;
  options.on_progress = [&](double f) { progress.update(f); };
  Executor executor(p.graph, options);
  g_executor = &executor;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGHUP, on_signal);  // the terminal went away: stop as for Ctrl-C
  RunSummary summary;
  try {
    summary = executor.run();
  } catch (const RunError& e) {
    progress.finish();
    g_executor = nullptr;
    write_failure_summary(out_dir / "summary.json", p, args.pipeline, e.what());
    if (e.in_open()) {
      // A configuration only the node itself could check: invalid input, as for the checks before.
      fmt::print(stderr, "error: {}\nNothing was run (sinks opened before the node may have emptied their files).\n", e.what());
      return kExitInvalid;
    }
    fmt::print(stderr, "error: {}\nThe run stopped; every node was closed, so outputs written so far in {} are complete.\n", e.what(),
               out_dir.string());
    return kExitFailure;
  }
  g_executor = nullptr;
  progress.finish();
  write_summary(out_dir / "summary.json", p, args.pipeline, summary);

  if (!args.quiet) {
    fmt::print("{:<20} {:<20} {:>9} {:>9} {:>9} {:>9} {:>12}\n", "node", "type", "in", "out", "mean ms", "max ms", "latency ms");
    for (const auto& n : summary.nodes)
      fmt::print("{:<20} {:<20} {:>9} {:>9} {:>9.3f} {:>9.3f} {:>12}\n", n.name, n.type, n.packets_in, n.packets_out,
                 n.calls ? 1e3 * n.total_seconds / static_cast<double>(n.calls) : 0.0, 1e3 * n.max_seconds,
                 n.latency_samples ? fmt::format("{:.3f}", latency_mean_ms(n)) : "-");
    for (const auto& e : summary.edges)
      if (e.drops > 0) fmt::print("dropped {} packets on {} -> {} (queue {}, drop_oldest)\n", e.drops, e.from, e.to, e.capacity);
    fmt::print("{} in {:.2f} s{}; outputs in {}{}\n", p.loaded.file.name, summary.wall_seconds, summary.interrupted ? " (interrupted)" : "",
               out_dir.string(), elsewhere.empty() ? "" : fmt::format(" and {}", fmt::join(elsewhere, ", ")));
  }
  return summary.interrupted && !args.live ? kExitInterrupted : kExitOk;
}

}  // namespace percept::cli
