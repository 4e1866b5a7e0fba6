// Streams a MOTChallenge file (a tracker's stored tracks.txt, or gt.txt) as Tracks, so a pipeline
// can score or replay stored output: frame f becomes one packet at t = (f - 1)/fps. Frames without
// rows emit nothing; a consumer reads their absence as "no tracks".
#include "mot_file.hpp"
#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace percept::tracking {

class MotSource final : public Node {
 public:
  static constexpr Output<Tracks> kTracks{"tracks", "the boxes of one frame, stamped (frame - 1)/fps"};
  static NodeContract contract() {
    return NodeContract("mot_source", "streams a MOTChallenge text file (frame,id,left,top,width,height,conf,...) as Tracks")
        .output(kTracks)
        .param(ParamSpec::existing_file("path", "the MOTChallenge file to read"))
        .param(ParamSpec::real("fps", "frame rate of the file's video").greater_than(0).in_unit("Hz"));
  }
  void open(Context& ctx) override {
    fps_ = ctx.param<double>("fps");
    frames_ = group_by_frame(read_mot_file(ctx.param<std::string>("path")));
    next_ = frames_.begin();
  }
  void process(Context& ctx) override {
    if (next_ == frames_.end()) {
      ctx.stop();
      return;
    }
    Tracks tracks;
    for (const MotRow& r : next_->second) tracks.items.push_back(track_of(r));
    ctx.emit(kTracks, mot_frame_time(next_->first, fps_), std::move(tracks));
    ++next_;
    ++emitted_;
    ctx.set_progress(static_cast<double>(emitted_) / static_cast<double>(frames_.size()));
  }

 private:
  double fps_ = 0;
  MotFrames frames_;
  MotFrames::const_iterator next_;
  std::size_t emitted_ = 0;
};

PERCEPT_REGISTER_NODE(MotSource);

}  // namespace percept::tracking
