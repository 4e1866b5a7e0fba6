// An annotated video like the seed's figures (overlay_drawing.hpp): each frame with the latest fused
// estimate, faces, histograms, tracks, ground truth and particle clouds drawn on a copy (never on the shared frame), written to MP4 (mp4v)
// or AVI (MJPG), plus a PNG still every `still_every` seconds for reports. The optional inputs are held: each frame shows the latest value
// that arrived at or before it.
#include <fmt/format.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <optional>

#include "image_checks.hpp"
#include "overlay_drawing.hpp"
#include "percept/plugin.hpp"

namespace percept::vision {

class OverlayWriter final : public Node {
 public:
  static constexpr Input<Image> kImage{"image", "the frames to annotate"};
  static constexpr Input<Detections> kFaces{"faces", "face detections (blue circles)"};
  static constexpr Input<AngleHistogram> kAudio{"audio", "p(A), top strip"};
  static constexpr Input<AngleHistogram> kVisual{"visual", "p(V), middle strip"};
  static constexpr Input<AngleHistogram> kFused{"fused", "the fused histogram, bottom strip"};
  static constexpr Input<DirectionEstimate> kEstimate{"estimate", "the fused speaker estimate (red circle)"};
  static constexpr Input<Tracks> kTruth{"truth", "ground-truth boxes (thin green), e.g. from mot_source"};
  static constexpr Input<Tracks> kTracks{"tracks", "a tracker's boxes (red, labelled id and confidence)"};
  static constexpr Input<Tracks> kRobotTracks{"robot_tracks", "a second tracker's boxes (magenta), e.g. the robot's"};
  static constexpr Input<ParticleSet> kParticles{"particles", "a particle filter's particles (yellow dots)"};
  static constexpr Input<ParticleSet> kRobotParticles{"robot_particles", "a second filter's particles with their headings (cyan)"};
  static NodeContract contract() {
    return NodeContract("overlay_writer", "writes an annotated video (estimate, faces, histogram strips, time) and PNG stills")
        .input(kImage)
        .optional_input(kFaces)
        .optional_input(kAudio)
        .optional_input(kVisual)
        .optional_input(kFused)
        .optional_input(kEstimate)
        .optional_input(kTruth)
        .optional_input(kTracks)
        .optional_input(kRobotTracks)
        .optional_input(kParticles)
        .optional_input(kRobotParticles)
        .param(ParamSpec::path("path", "the video to write: .mp4 (mp4v) or .avi (MJPG); its folder is created").ending_in({".mp4", ".avi"}))
        .param(ParamSpec::real("fps", "frame rate written into the video").defaults_to(30.0).greater_than(0).in_unit("Hz"))
        .param(ParamSpec::real("still_every", "a PNG still every this many seconds (next to the video); 0: none")
                   .defaults_to(0.0)
                   .at_least(0)
                   .in_unit("s"))
        .param(ParamSpec::existing_file("camera", "the camera calibration, for azimuth → column")
                   .defaults_to("config/cameras/head_camera.yaml"));
  }

  void open(Context& ctx) override {
    path_ = ctx.param<std::string>("path");
    const std::string ext = path_.extension().string();  // .mp4 or .avi (the contract says so)
    fourcc_ = ext == ".mp4" ? cv::VideoWriter::fourcc('m', 'p', '4', 'v') : cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
    fps_ = ctx.param<double>("fps");
    still_every_ = seconds_to_ns(ctx.param<double>("still_every"));
    try {
      camera_path_ = ctx.param<std::string>("camera");
      camera_ = CameraModel::load(camera_path_);
    } catch (const CameraModelError& e) {
      ctx.fail(fmt::format("param 'camera': {}", e.what()));
    }
    draws_angles_ =
        ctx.connected(kAudio.name) || ctx.connected(kVisual.name) || ctx.connected(kFused.name) || ctx.connected(kEstimate.name);
    std::error_code error;
    if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path(), error);
    if (error)
      ctx.fail(fmt::format("param 'path': cannot create the folder '{}' for the video: {}", path_.parent_path().string(), error.message()));
  }

  void process(Context& ctx) override {
    hold(ctx, kFaces, faces_), hold(ctx, kAudio, audio_), hold(ctx, kVisual, visual_), hold(ctx, kFused, fused_),
        hold(ctx, kEstimate, estimate_), hold(ctx, kTruth, truth_), hold(ctx, kTracks, tracks_), hold(ctx, kRobotTracks, robot_tracks_),
        hold(ctx, kParticles, particles_), hold(ctx, kRobotParticles, robot_particles_);
    const Image* image = ctx.get(kImage);
    if (image == nullptr) return;
    check_image(ctx, *image, kImage.name, false);
    if (draws_angles_)
      camera_pixels_per_image_pixel(ctx, fmt::format("input '{}'", kImage.name), image->pixels.cols(), image->pixels.rows(), camera_,
                                    camera_path_);
    cv::Mat frame = image->pixels.clone();
    if (frame.channels() == 1) cv::cvtColor(frame, frame, cv::COLOR_GRAY2BGR);
    draw_overlay(frame, camera_,
                 {ctx.timestamp(), ptr(faces_), ptr(audio_), ptr(visual_), ptr(fused_), ptr(estimate_), ptr(truth_), ptr(tracks_),
                  ptr(robot_tracks_), ptr(particles_), ptr(robot_particles_)});
    if (!writer_.isOpened()) {
      // The encoders (MJPG, MPEG-4) write nothing for tiny frames and crop odd sizes without a word.
      if (frame.cols < kSmallest || frame.rows < kSmallest)
        ctx.fail(fmt::format("the frame at t = {} s is {}×{}: the video encoders need frames of at least {}×{}",
                             format_seconds(ctx.timestamp()), frame.cols, frame.rows, kSmallest, kSmallest));
      size_ = frame.size();
      if (!writer_.open(path_.string(), fourcc_, fps_, cv::Size(size_.width + size_.width % 2, size_.height + size_.height % 2)))
        ctx.fail(
            fmt::format("param 'path': cannot write the video '{}' (no encoder for it, or the folder is not writable)", path_.string()));
    }
    if (frame.size() != size_)
      ctx.fail(fmt::format("the frame at t = {} s is {}×{}, the video's first frame {}×{}", format_seconds(ctx.timestamp()), frame.cols,
                           frame.rows, size_.width, size_.height));
    if (size_.width % 2 == 0 && size_.height % 2 == 0) {
      writer_.write(frame);
    } else {  // an odd size gets one black column or row at the right or bottom, so that no pixel is cropped
      cv::Mat even;
      cv::copyMakeBorder(frame, even, 0, size_.height % 2, 0, size_.width % 2, cv::BORDER_CONSTANT, cv::Scalar::all(0));
      writer_.write(even);
    }
    if (still_every_ > 0 && ctx.timestamp() >= next_still_) {
      const auto still = path_.parent_path() / fmt::format("{}_{:010.3f}.png", path_.stem().string(), ns_to_seconds(ctx.timestamp()));
      if (!cv::imwrite(still.string(), frame)) ctx.fail(fmt::format("cannot write the still '{}'", still.string()));
      next_still_ = ctx.timestamp() - ctx.timestamp() % still_every_ + still_every_;
    }
  }

  void close(Context&) override { writer_.release(); }

 private:
  template <class T>
  static void hold(Context& ctx, const Input<T>& port, std::optional<T>& held) {
    if (const T* v = ctx.get(port)) held = *v;
  }
  template <class T>
  static const T* ptr(const std::optional<T>& v) {
    return v ? &*v : nullptr;
  }

  static constexpr int kSmallest = 16;  // pixels
  std::filesystem::path path_;
  int fourcc_ = 0;
  double fps_ = 30;
  Timestamp still_every_ = 0, next_still_ = kTimestampMin;
  CameraModel camera_ = CameraModel::from_horizontal_fov(640, 480, 60);
  std::string camera_path_;
  bool draws_angles_ = false;  // the camera maps angles to columns; boxes and particles are drawn as they come
  cv::VideoWriter writer_;
  cv::Size size_;
  std::optional<Detections> faces_;
  std::optional<AngleHistogram> audio_, visual_, fused_;
  std::optional<DirectionEstimate> estimate_;
  std::optional<Tracks> truth_, tracks_, robot_tracks_;
  std::optional<ParticleSet> particles_, robot_particles_;
};

PERCEPT_REGISTER_NODE(OverlayWriter);

}  // namespace percept::vision
