// Streams a recording's ground truth (truth.csv, conventions.md) into a pipeline: one TruthRow per
// row, stamped at its `t`, for trainers and evaluation. The file is checked as it is read: missing
// columns, malformed cells and times out of order are errors naming the line and column.
#include <filesystem>

#include "percept/node.hpp"
#include "percept/plugin.hpp"
#include "scene/truth_csv.hpp"

namespace percept::sim {

class TruthSource final : public Node {
 public:
  static constexpr Output<TruthRow> kRows{"rows", "one truth row per line of truth.csv, stamped at its t"};
  static NodeContract contract() {
    return NodeContract("truth_source", "streams a recording's truth.csv (speaker azimuth, speaking, ...) as packets at their times")
        .output(kRows)
        .param(ParamSpec::existing_path("path", "truth.csv, or a recording folder holding it"));
  }

  void open(Context& ctx) override {
    std::filesystem::path path = ctx.param<std::string>("path");
    if (std::filesystem::is_directory(path)) path /= "truth.csv";
    try {
      rows_ = scene::read_truth_csv(path);
    } catch (const std::exception& e) {
      ctx.fail(e.what());
    }
  }

  void process(Context& ctx) override {
    if (next_ >= rows_.size()) return ctx.stop();
    const scene::TruthSample& s = rows_[next_++];
    ctx.emit(kRows, s.t, s.row);
    ctx.set_progress(static_cast<double>(next_) / static_cast<double>(rows_.size()));
  }

 private:
  std::vector<scene::TruthSample> rows_;
  std::size_t next_ = 0;
};

PERCEPT_REGISTER_NODE(TruthSource);

}  // namespace percept::sim
