// Where the head points against where the speaker is (issue 9's evaluation): per truth row
// (truth_source, body frame), the latest measured pan, the direction the head points in the body
// frame (90° + pan: straight ahead in the head frame, conventions.md), the speaker's body-frame
// azimuth and the signed pointing error, wrapped to (−180°, 180°]. A csv_sink turns the stream into
// pointing.csv, the pan-and-truth table that the following test and the plot read.
#include <cmath>

#include "percept/angles.hpp"
#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace percept::actuators {

struct PointingSample {
  double pan_deg = NAN;                   // measured
  double pointing_body_deg = NAN;         // 90° + pan
  double speaker_azimuth_body_deg = NAN;  // truth
  double error_deg = NAN;                 // pointing − speaker, wrapped
  double speaking = NAN;                  // 0/1; NaN when unknown
  double in_view = NAN;

  void describe(FieldWriter& w) const {
    w.begin_record();
    w.field("pan_deg", pan_deg);
    w.field("pointing_body_deg", pointing_body_deg);
    w.field("speaker_azimuth_body_deg", speaker_azimuth_body_deg);
    w.field("error_deg", error_deg);
    w.field("speaking", speaking);
    w.field("in_view", in_view);
  }
};

}  // namespace percept::actuators

PERCEPT_MESSAGE_TYPE(percept::actuators::PointingSample, "PointingSample",
                     "measured pan, pointing direction and the speaker's truth (body frame), and their difference");

namespace percept::actuators {

class PointingError final : public Node {
 public:
  static constexpr Input<TruthRow> kTruth{"truth", "the simulator's truth rows (speaker_azimuth_body_deg, speaking)"};
  static constexpr Input<HeadCommand> kPan{"pan", "the measured pan (pan_deg)"};
  static constexpr Output<PointingSample> kSample{"sample", "one row per truth row: pan, pointing, truth, error"};
  static NodeContract contract() {
    return NodeContract("pointing_error", "the head's pointing direction against the speaker's true body-frame azimuth, per truth row")
        .input(kTruth)
        .input(kPan)
        .output(kSample);
  }

  void process(Context& ctx) override {
    if (const HeadCommand* pan = ctx.get(kPan)) pan_ = pan->pan_deg;
    const TruthRow* truth = ctx.get(kTruth);
    if (truth == nullptr || std::isnan(pan_)) return;
    PointingSample s;
    s.pan_deg = pan_;
    s.pointing_body_deg = wrap_deg(90.0 + pan_);
    s.speaker_azimuth_body_deg = truth->speaker_azimuth_body_deg.value_or(NAN);
    s.error_deg = wrap_deg(s.pointing_body_deg - s.speaker_azimuth_body_deg);
    if (truth->speaking) s.speaking = *truth->speaking ? 1.0 : 0.0;
    if (truth->in_view) s.in_view = *truth->in_view ? 1.0 : 0.0;
    ctx.emit(kSample, ctx.timestamp(), s);
  }

 private:
  double pan_ = NAN;
};

PERCEPT_REGISTER_NODE(PointingError);

}  // namespace percept::actuators
