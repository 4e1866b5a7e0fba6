// Writes Tracks as a MOTChallenge tracks.txt (conventions.md "Run folders"): one line per track,
// `frame,id,left,top,width,height,conf,-1,-1,-1`, frame f for packets at t = (f - 1)/fps. Each line
// is complete when written, so the file stays valid if the run stops.
#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "mot_file.hpp"
#include "percept/node.hpp"
#include "percept/output_file.hpp"
#include "percept/plugin.hpp"

namespace percept::tracking {

class MotSink final : public Node {
 public:
  static constexpr Input<Tracks> kTracks{"tracks", "tracks stamped at frame times (frame 1 at t = 0)"};
  static NodeContract contract() {
    return NodeContract("mot_sink", "writes Tracks as a MOTChallenge text file (tracks.txt)")
        .input(kTracks)
        .param(ParamSpec::path("path", "the file to write (its folder is created)"))
        .param(ParamSpec::real("fps", "frame rate of the tracked video: frame f is at t = (f - 1)/fps").greater_than(0).in_unit("Hz"));
  }
  void open(Context& ctx) override {
    fps_ = ctx.param<double>("fps");
    const std::string path = ctx.param<std::string>("path");
    file_ = OutputFile(path);
  }
  void process(Context& ctx) override {
    const int frame = mot_frame_at(ctx.timestamp(), fps_);
    if (frame < 1) ctx.fail(fmt::format("tracks at t={} s come before frame 1 (t = 0)", format_seconds(ctx.timestamp())));
    if (frame <= last_frame_)
      ctx.fail(fmt::format("two tracks packets fall in frame {} at fps {} (the second at t={} s): is fps the tracker's frame rate?", frame,
                           fps_, format_seconds(ctx.timestamp())));
    last_frame_ = frame;
    std::string lines;
    for (const Track& t : ctx.require(kTracks).items) lines += format_mot_row(mot_row_of(frame, t)) + "\n";
    file_.write(lines);
  }
  void close(Context&) override { file_.close(); }

 private:
  double fps_ = 0;
  OutputFile file_;
  int last_frame_ = 0;
};

PERCEPT_REGISTER_NODE(MotSink);

}  // namespace percept::tracking
