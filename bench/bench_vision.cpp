// The vision branches' throughput (issue 7, "Measurements"), in one run with cv::setNumThreads(1):
//   BM_Decode                 decoding alone: a 640×480 MJPG AVI, frame by frame (cv::VideoCapture);
//   BM_ProtoObjectBranch      proto-objects → visual histogram (plugins/vision saliency.hpp and
//                             azimuth_histogram.hpp, the code of proto_objects and visual_histogram)
//                             on the decoded frames;
//   BM_FaceDetectorBranch     face detection (Haar, defaults of face_detector) → detection histogram
//                             on the same frames;
//   BM_AttendedFaceDetectorBranch  the same detector searching only around the two most salient
//                             proto-objects of each frame (face_detector's `regions`, the
//                             speaker localizer's `attended_faces`), segmentation included;
//   BM_ProtoObjectNodes       the proto-object branch as nodes: proto_objects then visual_histogram
//                             through the node harness (the real executor and plugin).
// Targets: the proto-object branch at ≥ 200 frames/s and ≥ 10× the face-detector branch.
// The clip (120 frames: the two Debian photos with faces moving over a textured background) is
// written once to /tmp; without the photos a synthetic skin disc stands in.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "azimuth_histogram.hpp"
#include "face_detection.hpp"
#include "percept/harness.hpp"
#include "saliency.hpp"

namespace {

using namespace percept;

constexpr int kFrames = 120;
const std::string kClip = "/tmp/percept_bench_vision_640x480_v1.avi";
const std::string kCamera = std::string(PERCEPT_SOURCE_DIR) + "/config/cameras/head_camera.yaml";

cv::Mat photo(const std::string& path, cv::Size size) {
  cv::Mat m = cv::imread(path, cv::IMREAD_COLOR);
  if (m.empty()) {
    m = cv::Mat(size, CV_8UC3, cv::Scalar(120, 112, 100));
    cv::circle(m, {size.width / 2, size.height / 2}, size.height / 3, cv::Scalar(140, 172, 224), cv::FILLED);
  }
  cv::resize(m, m, size, 0, 0, cv::INTER_AREA);
  return m;
}

void ensure_clip() {
  if (cv::VideoCapture probe(kClip); probe.isOpened() && probe.get(cv::CAP_PROP_FRAME_COUNT) == kFrames) return;
  const cv::Mat a = photo("/usr/lib/python3/dist-packages/skimage/data/astronaut.png", {256, 256});
  const cv::Mat m = photo("/usr/share/doc/opencv-doc/examples/data/messi5.jpg", {274, 171});
  cv::VideoWriter w(kClip, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30, {640, 480});
  if (!w.isOpened()) throw std::runtime_error("cannot write " + kClip);
  cv::RNG rng(3);
  cv::Mat background(480, 640, CV_8UC3);
  rng.fill(background, cv::RNG::UNIFORM, 60, 160);
  cv::GaussianBlur(background, background, {0, 0}, 6);
  for (int k = 0; k < kFrames; ++k) {
    cv::Mat f = background.clone();
    a.copyTo(f(cv::Rect(20 + 2 * k, 100, a.cols, a.rows)));
    m.copyTo(f(cv::Rect(340 - k, 300, m.cols, m.rows)));
    w.write(f);
  }
}

const std::vector<cv::Mat>& decoded() {
  static const std::vector<cv::Mat> frames = [] {
    ensure_clip();
    std::vector<cv::Mat> out;
    cv::VideoCapture cap(kClip);
    for (cv::Mat f; cap.read(f);) out.push_back(f.clone());
    return out;
  }();
  return frames;
}

void BM_Decode(benchmark::State& state) {
  cv::setNumThreads(1);
  ensure_clip();
  std::int64_t n = 0;
  for (auto _ : state) {
    cv::VideoCapture cap(kClip, cv::CAP_FFMPEG);
    for (cv::Mat f; cap.read(f); ++n) benchmark::DoNotOptimize(f.data);
  }
  state.SetItemsProcessed(n);
}

template <class Detect>
void run_branch(benchmark::State& state, Detect detect) {
  const auto& frames = decoded();
  vision::AzimuthHistogramBuilder hist(CameraModel::load(kCamera), AngleHistogram::uniform(), false);
  std::int64_t n = 0;
  double evidence = 0;
  for (auto _ : state) {
    for (const cv::Mat& f : frames) {
      for (const cv::Rect2d& box : detect(f)) hist.add({box.x + box.width / 2 - 0.5, box.y + box.height / 2 - 0.5}, 0.0, 1.0);
      hist.add_view(0.0);
      if (++n % 30 == 0) evidence += hist.take(0.0).has_evidence;  // one histogram per second of 30-fps video
    }
  }
  state.SetItemsProcessed(n);
  state.counters["histograms_with_evidence"] = benchmark::Counter(evidence / std::max<double>(1, static_cast<double>(n) / 30));
}

void BM_ProtoObjectBranch(benchmark::State& state) {
  cv::setNumThreads(1);
  vision::ProtoObjectSegmenter segmenter;
  run_branch(state, [&](const cv::Mat& f) {
    std::vector<cv::Rect2d> boxes;
    for (const auto& o : segmenter.segment(f)) boxes.push_back(o.box);
    return boxes;
  });
}

void BM_FaceDetectorBranch(benchmark::State& state) {
  cv::setNumThreads(1);
  vision::FaceDetection faces("/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml", {});
  run_branch(state, [&](const cv::Mat& f) {
    std::vector<cv::Rect2d> boxes;
    for (const auto& face : faces.detect(f)) boxes.push_back(face.box);
    return boxes;
  });
}

void BM_AttendedFaceDetectorBranch(benchmark::State& state) {
  cv::setNumThreads(1);
  vision::ProtoObjectSegmenter segmenter;
  vision::FaceDetection faces("/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml", {});
  run_branch(state, [&](const cv::Mat& f) {
    std::vector<vision::ProtoObject> objects = segmenter.segment(f);
    std::stable_sort(objects.begin(), objects.end(), [](const auto& a, const auto& b) { return a.saliency > b.saliency; });
    std::vector<cv::Rect> regions;
    for (std::size_t k = 0; k < objects.size() && k < 2; ++k) regions.push_back(vision::search_region(objects[k].box, 0.5, f.size()));
    std::vector<cv::Rect2d> boxes;
    for (const auto& face : faces.detect_in(f, regions)) boxes.push_back(face.box);
    return boxes;
  });
}

void BM_ProtoObjectNodes(benchmark::State& state) {
  cv::setNumThreads(1);
  setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1);
  const auto& frames = decoded();
  std::int64_t n = 0;
  for (auto _ : state) {
    NodeHarness objects("proto_objects");
    for (std::size_t k = 0; k < frames.size(); ++k)
      objects.feed("image", static_cast<Timestamp>(k) * kNanosPerSecond / 30, Image{ReadOnlyMat(frames[k].clone()), 0, "head"});
    objects.run();
    NodeHarness hist("visual_histogram", {{"camera", kCamera}});
    for (const Packet& p : objects.outputs("objects")) hist.feed("objects", p);
    hist.run();
    n += static_cast<std::int64_t>(frames.size());
  }
  state.SetItemsProcessed(n);
}

BENCHMARK(BM_Decode)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ProtoObjectBranch)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FaceDetectorBranch)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_AttendedFaceDetectorBranch)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_ProtoObjectNodes)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
