// Scores a tracker's output against MOTChallenge ground truth with CLEAR MOT and the ID measures
// (clear_mot.hpp) and writes the metrics as one JSON object when the run ends. Frames are numbered
// from the timestamps (frame 1 at t = 0); a ground-truth frame without a tracks packet is a frame
// without hypotheses.
#include <fmt/format.h>

#include <algorithm>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <utility>

#include "clear_mot.hpp"
#include "mot_file.hpp"
#include "percept/node.hpp"
#include "percept/output_file.hpp"
#include "percept/plugin.hpp"
#include "percept/text_quoting.hpp"

namespace percept::tracking {

namespace {

std::string json_number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }

}  // namespace

class ClearMot final : public Node {
 public:
  static constexpr Input<Tracks> kTracks{"tracks", "the tracker's output, stamped at frame times (frame 1 at t = 0)"};
  static NodeContract contract() {
    return NodeContract("clear_mot", "scores tracks against MOTChallenge ground truth (CLEAR MOT, IDF1) and writes the metrics as JSON")
        .input(kTracks)
        .param(ParamSpec::existing_file("ground_truth", "the MOTChallenge gt.txt to score against"))
        .param(
            ParamSpec::real("fps", "frame rate of the ground truth's video: frame f is at t = (f - 1)/fps").greater_than(0).in_unit("Hz"))
        .param(ParamSpec::choice("rule", {"iou", "floor_distance"},
                                 "when a track may match an object: box overlap, or distance between floor points (gt.txt's x, y and the "
                                 "track's floor position)")
                   .defaults_to("iou"))
        .param(ParamSpec::real("iou_threshold", "rule iou: the least IoU of a match").defaults_to(0.5).range(0, 1).greater_than(0))
        .param(ParamSpec::real("gate_m", "rule floor_distance: the farthest a match may be").defaults_to(0.3).greater_than(0).in_unit("m"))
        .param(ParamSpec::integer("target_id", "score this ground-truth id only (KSERA: the person, 1); 0 scores every object")
                   .defaults_to(0)
                   .at_least(0))
        .param(ParamSpec::path("path", "the metrics JSON to write (its folder is created)"));
  }

  void open(Context& ctx) override {
    ground_truth_path_ = ctx.param<std::string>("ground_truth");
    fps_ = ctx.param<double>("fps");
    path_ = ctx.param<std::string>("path");
    const std::vector<MotRow> rows = read_mot_file(ground_truth_path_);
    const int target = ctx.param<int>("target_id");
    if (target != 0 && std::none_of(rows.begin(), rows.end(), [&](const MotRow& r) { return r.id == target; }))
      ctx.fail(
          fmt::format("parameter 'ground_truth': '{}' has no row for target id {} ({} rows): there is nothing to score; "
                      "is it the recording's gt.txt? (target_id: 0 scores every object)",
                      ground_truth_path_, target, rows.size()));
    truth_ = group_by_frame(rows);
    next_truth_ = truth_.begin();
    const std::string rule = ctx.param<std::string>("rule");
    MatchRule match;
    if (rule == "iou") {
      threshold_ = {"iou_threshold", ctx.param<double>("iou_threshold")};
      match = iou_rule(threshold_.second);
    } else {
      threshold_ = {"gate_m", ctx.param<double>("gate_m")};
      match = floor_distance_rule(threshold_.second);
    }
    accumulator_.emplace(std::move(match), ctx.param<int>("target_id"));
  }

  void process(Context& ctx) override {
    try {
      score(ctx);
    } catch (...) {
      failed_ = true;  // metrics of a sequence cut short by a bad packet would read as a result
      throw;
    }
  }

  void close(Context& ctx) override {
    if (!accumulator_ || failed_ || written_) return;
    if (ctx.close_reason() != CloseReason::kEndOfStream) {
      ctx.warn(fmt::format("the run ended before the tracks did: no metrics written to '{}'", path_));
      return;
    }
    score_truth_before(std::numeric_limits<int>::max());
    write_json(accumulator_->counts());
    written_ = true;
  }

 private:
  void score(Context& ctx) {
    const Timestamp t = ctx.timestamp();
    const int frame = mot_frame_at(t, fps_);
    if (frame < 1) ctx.fail(fmt::format("tracks at t={} s come before frame 1 (t = 0)", format_seconds(t)));
    if (frame <= last_frame_)
      ctx.fail(fmt::format("tracks at t={} s and t={} s both fall in frame {} at fps {}: is fps the tracker's frame rate?",
                           format_seconds(last_time_), format_seconds(t), frame, fps_));
    if (!warned_off_grid_ && std::fabs(mot_frame_offset(t, fps_)) > 0.25) {
      ctx.warn(fmt::format("tracks at t={} s lie between frames at fps {}; scoring them as frame {}", format_seconds(t), fps_, frame));
      warned_off_grid_ = true;
    }
    score_truth_before(frame);
    std::vector<Labeled> truth;
    if (next_truth_ != truth_.end() && next_truth_->first == frame) truth = labeled((next_truth_++)->second);
    const Tracks* tracks = ctx.get(kTracks);
    try {
      accumulator_->update(frame, truth, tracks != nullptr ? labeled(*tracks) : std::vector<Labeled>{});
    } catch (const std::invalid_argument& e) {
      ctx.fail(fmt::format("frame {}: {}", frame, e.what()));
    }
    last_frame_ = frame;
    last_time_ = t;
  }

  // Ground-truth frames that no tracks packet reached: every object in them is missed.
  void score_truth_before(int frame) {
    for (; next_truth_ != truth_.end() && next_truth_->first < frame; ++next_truth_)
      accumulator_->update(next_truth_->first, labeled(next_truth_->second), {});
  }

  void write_json(const ClearMotCounts& c) const {
    const MatchRule& rule = accumulator_->rule();
    std::string json = "{\n";
    auto add = [&json](std::string_view key, const std::string& value) { json += fmt::format("  {}: {},\n", json_quote(key), value); };
    add("ground_truth", json_quote(ground_truth_path_));
    add("fps", json_number(fps_));
    add("rule", json_quote(rule.name));
    add(threshold_.first, json_number(threshold_.second));
    add("target_id", std::to_string(accumulator_->target_id()));
    add("num_frames", std::to_string(c.frames));
    add("num_objects", std::to_string(c.objects));
    add("num_predictions", std::to_string(c.predictions));
    add("num_detections", std::to_string(c.detections));
    add("num_switches", std::to_string(c.switches));
    add("num_false_positives", std::to_string(c.false_positives));
    add("num_misses", std::to_string(c.misses));
    add("num_unique_objects", std::to_string(c.unique_objects));
    add("mostly_tracked", std::to_string(c.mostly_tracked));
    add("partially_tracked", std::to_string(c.partially_tracked));
    add("mostly_lost", std::to_string(c.mostly_lost));
    add("num_fragmentations", std::to_string(c.fragmentations));
    add("mota", json_number(c.mota()));
    add("motp", json_number(c.motp()));
    add("motp_unit", json_quote(rule.unit));
    // The MOTChallenge devkit reports MOTP as mean IoU in percent.
    if (rule.name == "iou") add("motp_devkit_percent", json_number((1.0 - c.motp()) * 100.0));
    add("recall", json_number(c.recall()));
    add("precision", json_number(c.precision()));
    add("idf1", json_number(c.idf1()));
    add("idp", json_number(c.idp()));
    add("idr", json_number(c.idr()));
    add("idtp", std::to_string(c.id_true_positives));
    add("idfp", std::to_string(c.id_false_positives()));
    add("idfn", std::to_string(c.id_false_negatives()));
    json.resize(json.size() - 2);  // the last ",\n"
    json += "\n}\n";

    write_text_file(path_, json);
  }

  std::string ground_truth_path_, path_;
  double fps_ = 0;
  std::pair<std::string, double> threshold_;  // the rule's parameter, as given
  MotFrames truth_;
  MotFrames::const_iterator next_truth_;
  std::optional<ClearMotAccumulator> accumulator_;
  int last_frame_ = 0;
  Timestamp last_time_ = 0;
  bool warned_off_grid_ = false, failed_ = false, written_ = false;
};

PERCEPT_REGISTER_NODE(ClearMot);

}  // namespace percept::tracking
