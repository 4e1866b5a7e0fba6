// Frames from OpenCV's VideoCapture: a video file (AVI, MP4, MKV, ...), a camera index ("0") or device
// path ("/dev/video0", V4L2), or a GStreamer pipeline ending in appsink (any `source` holding " ! ").
// Timestamps (conventions.md "Time", frame 0 at t = 0): a file's from its container (Matroska's to the
// millisecond), or frame / `fps` when the container has none, when they stop increasing (a warning), with
// `timestamps: fps`, and for GStreamer pipelines (whose position OpenCV cannot query reliably); a live
// source's at capture, on the monotonic clock.
// A file or pipeline ends cleanly at its end. A file's damaged frames are skipped with a warning (on the
// FFmpeg backend, the default for files; GStreamer ends at the first). A live source that stops
// delivering frames is an error (the run stops, every node is closed, so what was written stays valid).
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace percept::vision {

namespace {

// A camera index ("0") or a GStreamer pipeline ("… ! …") is not a file; anything else, devices
// included, is, and must exist.
bool is_camera_index(const std::string& source) { return !source.empty() && source.find_first_not_of("0123456789") == std::string::npos; }
bool is_gstreamer_pipeline(const std::string& source) { return source.find(" ! ") != std::string::npos; }
bool names_a_video_file(const std::string& source) { return !is_camera_index(source) && !is_gstreamer_pipeline(source); }

}  // namespace

class VideoSource final : public Node {
 public:
  static constexpr Output<Image> kImage{"image", "decoded frames"};
  static NodeContract contract() {
    return NodeContract("video_source", "reads video from a file, a camera or a GStreamer pipeline (OpenCV VideoCapture)")
        .output(kImage)
        .param(ParamSpec::source("source", "a video file, a camera index (0), a device (/dev/video0) or a GStreamer pipeline",
                                 names_a_video_file))
        .param(ParamSpec::choice("backend", {"auto", "ffmpeg", "gstreamer", "v4l2"},
                                 "OpenCV's capture backend; auto: FFmpeg for files, GStreamer for pipelines, V4L2 for camera indices")
                   .defaults_to("auto"))
        .param(ParamSpec::choice("live", {"auto", "yes", "no"}, "live: stamped at capture, running dry is an error; auto: cameras")
                   .defaults_to("auto"))
        .param(ParamSpec::choice("timestamps", {"container", "fps"}, "file timestamps: the container's, or frame / fps")
                   .defaults_to("container"))
        .param(ParamSpec::real("fps", "frame rate for frame / fps stamps; 0: the container's").defaults_to(0.0).at_least(0).in_unit("Hz"))
        .param(ParamSpec::integer("width", "resize frames to this width; 0: as decoded").defaults_to(0).range(0, 16384).in_unit("px"))
        .param(ParamSpec::integer("height", "resize frames to this height; 0: as decoded").defaults_to(0).range(0, 16384).in_unit("px"))
        .param(
            ParamSpec::choice("color", {"bgr", "gray"}, "pixel format of the frames (a grey video is expanded to BGR)").defaults_to("bgr"))
        .param(ParamSpec::integer("max_frames", "stop after this many frames; 0: all").defaults_to(0).at_least(0))
        .param(ParamSpec::text("camera_id", "the camera id the images carry").defaults_to("head"));
  }

  void open(Context& ctx) override {
    source_ = ctx.param<std::string>("source");
    const bool pipeline = is_gstreamer_pipeline(source_);
    const bool index = is_camera_index(source_);
    const bool device = source_.rfind("/dev/", 0) == 0;
    const std::string live = ctx.param<std::string>("live");
    live_ = live == "yes" || (live == "auto" && (index || device));
    if (!pipeline && !index && !std::filesystem::exists(source_))
      ctx.fail(fmt::format(
          "param 'source': '{}' does not exist (a video file, a camera index, a /dev/video device or a GStreamer pipeline)", source_));
    const std::string b = ctx.param<std::string>("backend");
    // A file on `auto` goes to FFmpeg alone: given a damaged file, OpenCV's fall-through to the
    // GStreamer backend can block inside open() for good (seen with an AVI cut to 1000 bytes).
    const bool file = !pipeline && !index && !device;
    const bool ffmpeg = b == "ffmpeg" || (b == "auto" && file && cv::videoio_registry::hasBackend(cv::CAP_FFMPEG));
    const int api = ffmpeg                                          ? cv::CAP_FFMPEG
                    : b == "gstreamer" || (b == "auto" && pipeline) ? cv::CAP_GSTREAMER
                    : b == "v4l2"                                   ? cv::CAP_V4L2
                                                                    : cv::CAP_ANY;
    const bool ok = index ? capture_.open(std::stoi(source_), api == cv::CAP_ANY ? cv::CAP_V4L2 : api) : capture_.open(source_, api);
    if (!ok || !capture_.isOpened())
      ctx.fail(index ? fmt::format("param 'source': camera index {} cannot be opened (no such camera, or it is busy)", source_)
                     : fmt::format("param 'source': cannot open '{}' as video (backend {}): not a video, or no codec for it", source_, b));
    // GStreamer's position query is unreliable through OpenCV (opencv/opencv#19025): pipelines use fps.
    by_fps_ = ctx.param<std::string>("timestamps") == "fps" || pipeline;
    fps_ = ctx.param<double>("fps");
    if (fps_ <= 0) fps_ = capture_.get(cv::CAP_PROP_FPS);
    size_ = cv::Size(ctx.param<int>("width"), ctx.param<int>("height"));
    grey_ = ctx.param<std::string>("color") == "gray";
    max_frames_ = ctx.param<std::int64_t>("max_frames");
    frame_count_ = capture_.get(cv::CAP_PROP_FRAME_COUNT);
    camera_id_ = ctx.param<std::string>("camera_id");
  }

  void process(Context& ctx) override {
    cv::Mat frame;
    if (max_frames_ > 0 && frames_ >= max_frames_) return ctx.stop();
    if (!capture_.read(frame) && !read_past_damage(ctx, frame)) {
      if (live_) ctx.fail(fmt::format("the camera '{}' stopped delivering frames after {} frames (disconnected?)", source_, frames_));
      if (frames_ == 0)
        ctx.fail(fmt::format("'{}' opened, but not one frame could be decoded (unsupported codec or empty video)", source_));
      // A container's count can be an estimate from its duration, off by a frame or so; a file cut
      // short (an interrupted copy or recording) keeps the count of the whole. A count that includes
      // dropped frames (AVI's empty chunks of a variable frame rate) is short of frames, not of time.
      const bool reached_its_time = !by_fps_ && fps_ > 0 && ns_to_seconds(last_) + 2.0 / fps_ >= (frame_count_ - 1) / fps_;
      const bool short_of_count =
          frame_count_ > 0 && static_cast<double>(frames_) + 1 + 0.01 * frame_count_ < frame_count_ && !reached_its_time;
      const std::string read = short_of_count ? fmt::format("{} of the {} frames its container announces", frames_, frame_count_)
                                              : fmt::format("{} frames", frames_);
      if (damaged_ > 0)
        ctx.warn(fmt::format("'{}' ended after {}; {} damaged stretch{} skipped, the first {}", source_, read, damaged_,
                             damaged_ == 1 ? " was" : "es were",
                             damaged_at_start_ ? std::string("at its start") : "after " + format_seconds(first_damage_) + " s"));
      else if (short_of_count)
        ctx.warn(fmt::format("'{}' ended after {}: the file may be cut short, or damaged toward its end", source_, read));
      return ctx.stop();
    }
    if (frame.empty() || frame.cols == 0 || frame.rows == 0)
      ctx.fail(fmt::format("frame {} of '{}' is empty ({}×{})", frames_, source_, frame.cols, frame.rows));
    const Timestamp t = stamp(ctx);
    if (size_.width > 0 || size_.height > 0) {
      const cv::Size to(size_.width > 0 ? size_.width : frame.cols, size_.height > 0 ? size_.height : frame.rows);
      if (to != frame.size()) cv::resize(frame, frame, to, 0, 0, to.area() < frame.size().area() ? cv::INTER_AREA : cv::INTER_LINEAR);
    }
    if (grey_ && frame.channels() == 3) cv::cvtColor(frame, frame, cv::COLOR_BGR2GRAY);
    if (!grey_ && frame.channels() == 1) cv::cvtColor(frame, frame, cv::COLOR_GRAY2BGR);
    ctx.emit(kImage, t, Image{ReadOnlyMat(std::move(frame)), t, camera_id_});
    ++frames_;
    if (frame_count_ > 0) ctx.set_progress(std::min(1.0, static_cast<double>(frames_) / frame_count_));
  }

  void close(Context&) override { capture_.release(); }

 private:
  // A damaged frame in a file (a bad sector, a torn copy) fails read() while the frames after it still
  // decode: OpenCV's FFmpeg reader gives up on a frame after its decode attempts but keeps its place,
  // so reading on recovers the rest of the file, stamped by the container (the lost frames leave a gap
  // in time, not a shift). At the true end every further read fails at once, so reading on as far as
  // the frames the container announces, and 64 reads beyond, costs nothing there.
  bool read_past_damage(Context& ctx, cv::Mat& frame) {
    if (live_ || capture_.getBackendName() != "FFMPEG") return false;
    // Bounded by the frames read so far too: a header's count can be garbage (2³² frames).
    const double announced_left = std::max(0.0, frame_count_ - static_cast<double>(frames_));
    const auto reads = 64 + static_cast<std::int64_t>(std::min(announced_left, std::max(64.0, static_cast<double>(frames_))));
    for (std::int64_t attempt = 0; attempt < reads; ++attempt) {
      if (!capture_.read(frame)) continue;
      if (damaged_++ == 0) {
        first_damage_ = last_;
        damaged_at_start_ = frames_ == 0;
        const std::string where = damaged_at_start_ ? "at its start" : fmt::format("after {} s", format_seconds(last_));
        ctx.warn(fmt::format("'{}' is damaged {}: what could not be decoded was skipped{}", source_, where,
                             by_fps_ ? "; with frame / fps stamps the frames after it are stamped early by the frames lost" : ""));
      }
      return true;
    }
    return false;
  }

  Timestamp stamp(Context& ctx) {
    Timestamp t = 0;
    if (live_) {
      const auto now = std::chrono::steady_clock::now();
      if (frames_ == 0) first_ = now;
      t = std::chrono::duration_cast<std::chrono::nanoseconds>(now - first_).count();
    } else {
      const double ms = capture_.get(cv::CAP_PROP_POS_MSEC);
      if (!by_fps_ && (frames_ == 0 || ms > 0)) {
        // Frame 0 at t = 0. OpenCV counts the position from the stream's start, so when the first frames
        // were lost to damage the first one read keeps its time after them.
        if (frames_ == 0) origin_ms_ = damaged_at_start_ ? 0.0 : ms;
        t = seconds_to_ns((ms - origin_ms_) / 1000.0);
      } else {
        if (fps_ <= 0) ctx.fail(fmt::format("'{}' carries neither timestamps nor a frame rate: set fps", source_));
        t = std::llround(static_cast<double>(frames_) * 1e9 / fps_);
      }
    }
    if (frames_ > 0 && t <= last_) {
      if (!live_ && !by_fps_) {
        if (fps_ <= 0)
          ctx.fail(fmt::format("frame {} of '{}' is stamped {} s, not after the previous frame ({} s), and there is no frame rate: set fps",
                               frames_, source_, format_seconds(t), format_seconds(last_)));
        ctx.warn(fmt::format("frame {} of '{}' is stamped {} s, not after the previous frame: frames are stamped frame / fps from here on",
                             frames_, source_, format_seconds(t)));
        by_fps_ = true;
        t = std::llround(static_cast<double>(frames_) * 1e9 / fps_);
      }
      t = std::max(t, last_ + 1);  // two captures within one clock tick
    }
    return last_ = t;
  }

  std::string source_, camera_id_;
  cv::VideoCapture capture_;
  bool live_ = false, by_fps_ = false, grey_ = false;
  double fps_ = 0, frame_count_ = 0, origin_ms_ = 0;
  cv::Size size_;
  std::int64_t frames_ = 0, max_frames_ = 0;
  Timestamp last_ = 0, first_damage_ = 0;
  int damaged_ = 0;  // stretches of the file read past
  bool damaged_at_start_ = false;
  std::chrono::steady_clock::time_point first_;
};

PERCEPT_REGISTER_NODE(VideoSource);

}  // namespace percept::vision
