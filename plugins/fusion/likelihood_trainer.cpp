// `likelihood_trainer`: the training phase of the seed (algorithms.md §A6; seed 000 §4.6) as a sink.
// For each period it takes the audio and visual histograms (stamped at the period's end T) and the
// truth rows of [T − period, T): the median true azimuth gives the row k, and the histogram is added
// to row k of P(A|S) when the speaker spoke in at least half of the rows, of P(V|S) when they were in
// view; periods in which the head pan changed by more than `max_pan_change` are skipped (the head
// stays still in training). At the end of the stream it writes the tables (likelihood_tables.hpp)
// with their provenance, and a heat map of each next to them (<name>_audio.png, <name>_vision.png).
// With `accumulate` it continues the tables already in `path`, so that `percept train` can run one
// recording at a time.
#include <fmt/format.h>

#include <deque>
#include <filesystem>

#include "heat_map.hpp"
#include "percept/node.hpp"
#include "percept/output_file.hpp"
#include "percept/plugin.hpp"
#include "period_truth.hpp"
#include "table_accumulator.hpp"

namespace percept::fusion {

class LikelihoodTrainer final : public Node {
 public:
  static constexpr Input<AngleHistogram> kAudio{"audio", "p(A) per period"};
  static constexpr Input<AngleHistogram> kVision{"vision", "p(V) per period, stamped like the audio"};
  static constexpr Input<TruthRow> kTruth{"truth", "the recording's truth rows (truth_source)"};
  static NodeContract contract() {
    return NodeContract("likelihood_trainer", "accumulates labelled histograms into the likelihood tables P(A|S), P(V|S) and writes them")
        .optional_input(kAudio)
        .optional_input(kVision)
        .input(kTruth)
        .param(ParamSpec::path("path", "the table file to write (YAML); heat maps are written next to it"))
        .param(ParamSpec::boolean("accumulate", "continue the tables already in `path` (if it exists)").defaults_to(false))
        .param(ParamSpec::real("period", "the histograms' period").defaults_to(1.0).greater_than(0).in_unit("s"))
        .param(
            ParamSpec::real("max_pan_change", "skip periods in which the head turned by more").defaults_to(5.0).at_least(0).in_unit("deg"))
        .param(ParamSpec::text("dataset", "provenance: the data set trained on").defaults_to("unknown"))
        .param(ParamSpec::text("recording", "provenance: the recording of this run").defaults_to(""))
        .param(ParamSpec::text("revision", "provenance: the code revision").defaults_to("unknown"))
        .param(ParamSpec::text("command", "provenance: the command that regenerates the tables").defaults_to(""));
  }

  void open(Context& ctx) override {
    path_ = ctx.param<std::string>("path");
    period_ = seconds_to_ns(ctx.param<double>("period"));
    max_pan_change_ = ctx.param<double>("max_pan_change");
    if (ctx.param<bool>("accumulate") && std::filesystem::exists(path_)) {
      try {
        previous_ = load_likelihood_tables(path_);
      } catch (const std::exception& e) {
        ctx.fail(fmt::format("cannot continue the tables: {}", e.what()));
      }
    }
  }

  void process(Context& ctx) override {
    const Timestamp t = ctx.timestamp();
    const AngleHistogram* audio = ctx.get(kAudio);
    const AngleHistogram* vision = ctx.get(kVision);
    if (audio || vision) {
      while (!rows_.empty() && rows_.front().first < t - period_) rows_.pop_front();
      std::vector<TruthRow> rows;
      for (const auto& [rt, row] : rows_) rows.push_back(row);
      const PeriodTruth truth = period_truth(rows);
      try {
        if (audio && truth.speaking) add(*audio, truth, audio_, "audio");
        if (vision && truth.in_view) add(*vision, truth, vision_, "visual");
      } catch (const std::invalid_argument& e) {
        ctx.fail(fmt::format("at t = {} s: {}", format_seconds(t), e.what()));
      }
      rows_.clear();
    }
    if (const TruthRow* row = ctx.get(kTruth)) rows_.emplace_back(t, *row);
  }

  void close(Context& ctx) override {
    if (ctx.close_reason() != CloseReason::kEndOfStream) return;  // a cut-short run leaves no tables
    if (edges_.empty() && previous_) start(previous_->edges_deg);
    if (edges_.empty()) return ctx.warn("no histogram reached the trainer: no tables written");
    LikelihoodTables t;
    t.edges_deg = edges_;
    t.audio = audio_.table();
    t.vision = vision_.table();
    t.provenance = previous_ ? previous_->provenance : std::map<std::string, std::string>{};
    for (const char* key : {"dataset", "revision", "command"}) t.provenance[key] = ctx.param<std::string>(key);
    const std::string recording = ctx.param<std::string>("recording");
    if (!recording.empty()) t.provenance["recordings"] += (t.provenance["recordings"].empty() ? "" : ",") + recording;
    t.parameters = {{"period_s", fmt::format("{}", ns_to_seconds(period_))}, {"max_pan_change_deg", fmt::format("{}", max_pan_change_)}};
    write_text_file(path_, format_likelihood_tables(t));
    const std::filesystem::path base = std::filesystem::path(path_).replace_extension();
    write_heat_map(t.audio.rows, edges_, "P(A|S): rows true bin, columns audio histogram", base.string() + "_audio.png");
    write_heat_map(t.vision.rows, edges_, "P(V|S): rows true bin, columns visual histogram", base.string() + "_vision.png");
  }

 private:
  void start(const std::vector<double>& edges) {
    edges_ = edges;
    audio_ = vision_ = TableAccumulator(static_cast<int>(edges.size()) - 1);
    if (!previous_) return;
    audio_.add_table(previous_->audio);
    vision_.add_table(previous_->vision);
  }
  void add(const AngleHistogram& h, const PeriodTruth& truth, TableAccumulator& acc, const char* what) {
    if (edges_.empty()) start(previous_ ? previous_->edges_deg : h.edges_deg);
    require_same_edges(h.edges_deg, std::string(what) + " histogram", edges_, previous_ ? "tables in " + path_ : "first histogram");
    const std::optional<Evidence> e = evidence_of(h, what);
    if (!e || !truth.azimuth_head_deg || truth.pan_change_deg > max_pan_change_) return;
    if (const int bin = h.bin_of(*truth.azimuth_head_deg); bin >= 0) acc.add(bin, *e);
  }

  std::string path_;
  Timestamp period_ = kNanosPerSecond;
  double max_pan_change_ = 5.0;
  std::optional<LikelihoodTables> previous_;
  std::vector<double> edges_;
  TableAccumulator audio_, vision_;
  std::deque<std::pair<Timestamp, TruthRow>> rows_;
};

PERCEPT_REGISTER_NODE(LikelihoodTrainer);

}  // namespace percept::fusion
