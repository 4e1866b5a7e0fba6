// Shared helpers of the vision tests: the labelled face photos, lighting transforms, synthetic frames,
// the camera's column ↔ azimuth mapping written out from conventions.md (independent of CameraModel).
#pragma once

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "percept/harness.hpp"
#include "pipeline_runner.hpp"

namespace percept::vision_test {

inline const std::string kSharedFaces = std::string(PERCEPT_SOURCE_DIR) + "/../shared/data/faces";
inline const std::string kHeadCamera = std::string(PERCEPT_SOURCE_DIR) + "/config/cameras/head_camera.yaml";

class VisionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1); }
};

struct LabelledImage {
  std::string name;
  cv::Mat bgr;
  std::vector<cv::Rect2d> faces;
};

// ../shared/data/faces (truth.csv) and the Debian photos (tests/vision/data/debian_faces.csv); the
// images that are absent are left out and named in `missing`.
inline std::vector<LabelledImage> labelled_images(std::vector<std::string>* missing = nullptr) {
  std::map<std::string, LabelledImage> by_path;
  std::vector<std::string> order;
  auto read = [&](const std::string& csv, const std::string& folder) {
    std::ifstream in(csv);
    if (!in) {
      if (missing) missing->push_back(csv);
      return;
    }
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::stringstream ss(line);
      std::string name, cell;
      std::getline(ss, name, ',');
      double v[4];
      for (double& x : v) std::getline(ss, cell, ','), x = std::stod(cell);
      const std::string path = folder.empty() ? name : folder + "/" + name;
      if (!by_path.count(path)) order.push_back(path), by_path[path].name = std::filesystem::path(path).filename().string();
      by_path[path].faces.emplace_back(v[0], v[1], v[2], v[3]);
    }
  };
  read(kSharedFaces + "/truth.csv", kSharedFaces + "/images");
  read(std::string(PERCEPT_TEST_DATA_DIR) + "/vision/data/debian_faces.csv", "");
  std::vector<LabelledImage> out;
  for (const auto& path : order) {
    LabelledImage li = by_path[path];
    li.bgr = cv::imread(path, cv::IMREAD_COLOR);
    if (li.bgr.empty()) {
      if (missing) missing->push_back(path);
      continue;
    }
    out.push_back(std::move(li));
  }
  return out;
}

inline double iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double inter = (a & b).area();
  return inter <= 0 ? 0.0 : inter / (a.area() + b.area() - inter);
}

// A lighting: von Kries gains on linear sRGB (B, G, R), an exposure factor, then sensor noise (σ, 8-bit).
struct Lighting {
  const char* name;
  cv::Vec3d gains;
  double exposure;
  double noise;
};
// daylight: the photo as it is. warm: a 3200 K halogen lamp (linear-sRGB white (R, G, B) = (1, 0.52,
// 0.19) from CIE xy (0.4234, 0.3990)) with the camera's white balance removing half of the cast in log
// terms, (1, 0.72, 0.44). dim_warm: the same 1.7 EV darker (×0.3) with noise σ = 2. tungsten_raw: the
// full cast, no white balance at all, ×0.5, noise σ = 2.
inline const std::vector<Lighting>& lightings() {
  static const std::vector<Lighting> l{{"daylight", {1, 1, 1}, 1.0, 0},
                                       {"warm", {0.44, 0.72, 1.0}, 1.0, 0},
                                       {"dim_warm", {0.44, 0.72, 1.0}, 0.3, 2},
                                       {"tungsten_raw", {0.19, 0.52, 1.0}, 0.5, 2}};
  return l;
}

inline cv::Mat relight(const cv::Mat& bgr, const Lighting& l, int seed = 7) {
  cv::Mat lut(1, 256, CV_64F);
  for (int i = 0; i < 256; ++i) {
    const double s = i / 255.0;
    lut.at<double>(i) = s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
  }
  cv::Mat out(bgr.size(), CV_8UC3);
  for (int r = 0; r < bgr.rows; ++r)
    for (int c = 0; c < bgr.cols; ++c)
      for (int k = 0; k < 3; ++k) {
        const double lin = std::min(1.0, lut.at<double>(bgr.at<cv::Vec3b>(r, c)[k]) * l.gains[k] * l.exposure);
        const double s = lin <= 0.0031308 ? 12.92 * lin : 1.055 * std::pow(lin, 1 / 2.4) - 0.055;
        out.at<cv::Vec3b>(r, c)[k] = cv::saturate_cast<uchar>(255.0 * s);
      }
  if (l.noise > 0) {
    cv::Mat noise(out.size(), CV_16SC3), wide;
    cv::RNG rng(static_cast<std::uint64_t>(seed));
    rng.fill(noise, cv::RNG::NORMAL, 0, l.noise);
    out.convertTo(wide, CV_16SC3);
    wide += noise;
    wide.convertTo(out, CV_8UC3);
  }
  return out;
}

// conventions.md: θ = 90° + atan((cx − u)/fx); the head camera has fx = 320 / tan 30°, cx = 319.5.
inline constexpr double kFx = 320.0 / 0.57735026918962576;
inline double column_of_azimuth(double deg) { return 319.5 - kFx * std::tan((deg - 90.0) * M_PI / 180.0); }
inline double azimuth_of_column(double u) { return 90.0 + std::atan((319.5 - u) / kFx) * 180.0 / M_PI; }

// A 640×480 frame: a mildly textured blue-grey background with a skin-coloured disc (RGB 224, 172, 140).
inline cv::Mat frame_with_skin_disc(double u, double v, int radius, int seed = 1) {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(120, 112, 100));
  cv::Mat noise(img.size(), CV_8UC3);
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  rng.fill(noise, cv::RNG::UNIFORM, 0, 12);
  img += noise;
  if (radius > 0)
    cv::circle(img, cv::Point(static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v))), radius, cv::Scalar(140, 172, 224),
               cv::FILLED);
  return img;
}

inline Image image_of(cv::Mat m) { return Image{ReadOnlyMat(std::move(m)), 0, "head"}; }

inline void expect_run_error(NodeHarness& h, const std::string& what) {
  try {
    h.run();
    ADD_FAILURE() << "expected an error containing: " << what;
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(what));
  }
}

}  // namespace percept::vision_test
