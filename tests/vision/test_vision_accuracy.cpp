// Accuracy on real photographs (../shared/data/faces, 4 PASCAL VOC images with 18 labelled faces, and
// the two Debian photos with one face each, labelled in tests/vision/data): the face detector's recall
// and precision at IoU ≥ 0.5, the skin model under four lightings, and how often the strongest
// proto-object lies on a labelled face. Skips with a message when the photos are absent.
#include <algorithm>
#include <array>
#include <map>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "face_detection.hpp"
#include "saliency.hpp"
#include "skin_model.hpp"
#include "vision_test_support.hpp"

namespace percept {
namespace {

using vision_test::LabelledImage;
using vision_test::VisionTest;

class VisionAccuracy : public VisionTest {
 protected:
  void SetUp() override {
    std::vector<std::string> missing;
    images_ = vision_test::labelled_images(&missing);
    if (!missing.empty()) {
      std::string what;
      for (const auto& m : missing) what += " " + m;
      GTEST_SKIP() << "labelled photos absent (install opencv-doc and python3-skimage; ../shared/data/faces):" << what;
    }
  }
  std::vector<LabelledImage> images_;
};

TEST_F(VisionAccuracy, FaceDetectorRecallAndPrecisionAtIoU50) {
  std::size_t truth = 0, detected = 0, matched = 0;
  NodeHarness h("face_detector");
  for (std::size_t i = 0; i < images_.size(); ++i)
    h.feed("image", static_cast<Timestamp>(i), vision_test::image_of(images_[i].bgr.clone()));
  h.run();
  const auto out = h.values<Detections>("faces");
  ASSERT_EQ(out.size(), images_.size());
  for (std::size_t i = 0; i < images_.size(); ++i) {
    std::vector<bool> used(images_[i].faces.size(), false);
    std::size_t here = 0;
    for (const Detection& d : out[i].items) {  // greedy: each detection takes its best free face
      double best = 0.5;
      int at = -1;
      for (std::size_t f = 0; f < images_[i].faces.size(); ++f) {
        const double o = vision_test::iou(cv::Rect2d(d.box.x, d.box.y, d.box.width, d.box.height), images_[i].faces[f]);
        if (!used[f] && o >= best) best = o, at = static_cast<int>(f);
      }
      if (at >= 0) used[static_cast<std::size_t>(at)] = true, ++here;
    }
    truth += images_[i].faces.size();
    detected += out[i].items.size();
    matched += here;
    std::printf("  %-18s faces %zu, detections %zu, matched %zu\n", images_[i].name.c_str(), images_[i].faces.size(), out[i].items.size(),
                here);
  }
  const double recall = static_cast<double>(matched) / static_cast<double>(truth);
  const double precision = detected ? static_cast<double>(matched) / static_cast<double>(detected) : 0.0;
  std::printf("  face_detector (haarcascade_frontalface_default, defaults): recall %.3f (%zu/%zu), precision %.3f (%zu/%zu)\n", recall,
              matched, truth, precision, matched, detected);
  EXPECT_EQ(truth, 20u);
  // Measured: recall 0.700 (14/20), precision 0.824 (14/17); plugins/vision/README.md.
  EXPECT_GE(recall, 0.70);
  EXPECT_GE(precision, 0.82);

  // The peer: OpenCV's cascade called directly as its documentation shows (grey, equalized,
  // detectMultiScale with the node's documented defaults 1.1, 4 and 24 px). The node must find
  // exactly its faces, so the numbers above are OpenCV's detector's, not the node's own.
  cv::CascadeClassifier peer("/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml");
  ASSERT_FALSE(peer.empty());
  for (std::size_t i = 0; i < images_.size(); ++i) {
    cv::Mat grey;
    cv::cvtColor(images_[i].bgr, grey, cv::COLOR_BGR2GRAY);
    cv::equalizeHist(grey, grey);
    std::vector<cv::Rect> expected;
    peer.detectMultiScale(grey, expected, 1.1, 4, 0, cv::Size(24, 24));
    std::vector<std::array<double, 4>> theirs, ours;
    for (const auto& r : expected)
      theirs.push_back({static_cast<double>(r.x), static_cast<double>(r.y), static_cast<double>(r.width), static_cast<double>(r.height)});
    for (const Detection& d : out[i].items) ours.push_back({d.box.x, d.box.y, d.box.width, d.box.height});
    std::sort(theirs.begin(), theirs.end());
    std::sort(ours.begin(), ours.end());
    EXPECT_EQ(ours, theirs) << images_[i].name;
  }
}

// Attention-gated detection (`regions`), searched around the labelled faces only: it finds about as
// many of them as the whole-frame search (each crop is equalized on its own, so not always the same
// ones), every face it reports lies within the searched area (no crop offset lost), and with no region
// it searches nothing; at full resolution and with frames reduced to 480 columns first.
TEST_F(VisionAccuracy, FacesSearchedAroundRegionsAreFoundThereAndNowhereElse) {
  auto found = [](const std::vector<Detection>& faces, const cv::Rect2d& truth) {
    return std::any_of(faces.begin(), faces.end(), [&](const Detection& d) {
      return vision_test::iou(cv::Rect2d(d.box.x, d.box.y, d.box.width, d.box.height), truth) >= 0.5;
    });
  };
  for (const int detect_width : {0, 480}) {
    const std::map<std::string, std::string> params{{"detect_width", std::to_string(detect_width)}};
    NodeHarness whole("face_detector", params), gated("face_detector", params), nowhere("face_detector", params);
    for (std::size_t i = 0; i < images_.size(); ++i) {
      const auto t = static_cast<Timestamp>(i);
      Detections regions;
      for (const auto& f : images_[i].faces) regions.items.push_back({{f.x, f.y, f.width, f.height}, 1.0, "face"});
      whole.feed("image", t, vision_test::image_of(images_[i].bgr.clone()));
      gated.feed("image", t, vision_test::image_of(images_[i].bgr.clone()));
      gated.feed("regions", t, regions);
      nowhere.feed("image", t, vision_test::image_of(images_[i].bgr.clone()));
      nowhere.feed("regions", t, Detections{});
    }
    whole.run();
    gated.run();
    nowhere.run();
    const auto all = whole.values<Detections>("faces"), around = gated.values<Detections>("faces"),
               none = nowhere.values<Detections>("faces");
    ASSERT_EQ(around.size(), images_.size());
    ASSERT_EQ(none.size(), images_.size());
    std::size_t found_whole = 0, found_gated = 0, faces = 0;
    for (std::size_t i = 0; i < images_.size(); ++i) {
      cv::Rect2d searched;  // the bounding box of every grown region: overlapping ones are searched as theirs
      for (const auto& f : images_[i].faces) {
        ++faces;
        found_whole += found(all[i].items, f);
        found_gated += found(around[i].items, f);
        const double grow = 0.5 * std::max(f.width, f.height);
        searched |= cv::Rect2d(f.x - grow - 1, f.y - grow - 1, f.width + 2 * grow + 2, f.height + 2 * grow + 2);
      }
      EXPECT_TRUE(none[i].items.empty()) << images_[i].name;
      for (const Detection& d : around[i].items) {
        const cv::Rect2d box(d.box.x, d.box.y, d.box.width, d.box.height);
        EXPECT_EQ(searched & box, box) << images_[i].name << ", detect_width " << detect_width << ": a face outside the searched area";
      }
    }
    std::printf("  detect_width %d: labelled faces found by the whole-frame search %zu, around the labelled boxes %zu (of %zu)\n",
                detect_width, found_whole, found_gated, faces);
    // Measured: whole frame 14 / 15, around the labelled boxes 14 / 14 (full resolution / 480 columns).
    EXPECT_GE(found_gated, 14u) << "detect_width " << detect_width;
    EXPECT_GE(found_gated + 1, found_whole) << "detect_width " << detect_width;
  }
}

// With `regions` connected, a frame whose timestamp has no regions packet (the streams stamped
// differently) is not searched, and the node says so once instead of failing or guessing.
TEST_F(VisionAccuracy, AFrameWithoutARegionsPacketIsNotSearchedAndIsWarnedAbout) {
  NodeHarness h("face_detector");
  h.feed("image", 0, vision_test::image_of(images_[0].bgr.clone()));
  h.feed("image", 2, vision_test::image_of(images_[0].bgr.clone()));
  h.feed("regions", 1, Detections{{{{0, 0, 100, 100}, 1.0, "x"}}});
  ::testing::internal::CaptureStderr();
  h.run();
  const std::string warnings = ::testing::internal::GetCapturedStderr();
  const auto out = h.values<Detections>("faces");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(out[0].items.empty());
  EXPECT_TRUE(out[1].items.empty());
  EXPECT_NE(warnings.find("has no `regions` packet at its timestamp and is not searched"), std::string::npos) << warnings;
  EXPECT_EQ(warnings.find("no `regions` packet"), warnings.rfind("no `regions` packet")) << "warned more than once: " << warnings;
}

// detectMultiScale gathers candidates on OpenCV's thread pool; the node's faces must not depend on
// which thread finished first. The group photos have six and seven faces.
TEST_F(VisionAccuracy, FacesComeOutLeftToRightWhateverOpenCVsThreads) {
  const int threads = cv::getNumThreads();
  cv::setNumThreads(4);
  vision::FaceDetection detector("/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml", {});
  for (const LabelledImage& image : images_) {
    const auto first = detector.detect(image.bgr);
    for (std::size_t k = 1; k < first.size(); ++k)
      EXPECT_LE(std::tie(first[k - 1].box.x, first[k - 1].box.y), std::tie(first[k].box.x, first[k].box.y)) << image.name;
    for (int run = 0; run < 4; ++run) {
      const auto again = detector.detect(image.bgr);
      ASSERT_EQ(again.size(), first.size()) << image.name;
      for (std::size_t k = 0; k < first.size(); ++k) EXPECT_EQ(again[k].box, first[k].box) << image.name << " face " << k;
    }
  }
  cv::setNumThreads(threads);
}

// The skin model's recall on the inner part of each face box (the middle half of its width, from a
// quarter to 85% of its height: cheeks, nose, mouth) and its rate on the background (everything outside
// each face box grown to twice its size; hands, arms and necks count as background, so the rate is an
// upper bound), with and without the white balance, under the four lightings of the test support.
TEST_F(VisionAccuracy, SkinModelHoldsUnderDaylightAndDimWarmLight) {
  for (const bool balance : {false, true}) {
    vision::SkinModelParams p;
    p.white_balance = balance;
    const vision::SkinModel model(p);
    for (const auto& lighting : vision_test::lightings()) {
      double hit = 0, inner = 0, false_hit = 0, background = 0;
      for (const auto& li : images_) {
        const cv::Mat skin = model.likelihood(vision_test::relight(li.bgr, lighting)) >= 128;
        cv::Mat in = cv::Mat::zeros(skin.size(), CV_8U), near = cv::Mat::zeros(skin.size(), CV_8U);
        for (const auto& b : li.faces) {
          cv::rectangle(in, cv::Rect(cv::Rect2d(b.x + b.width / 4, b.y + b.height / 4, b.width / 2, b.height * 0.6)), 255, cv::FILLED);
          cv::rectangle(near, cv::Rect(cv::Rect2d(b.x - b.width / 2, b.y - b.height / 2, 2 * b.width, 2 * b.height)), 255, cv::FILLED);
        }
        hit += cv::countNonZero(skin & in), inner += cv::countNonZero(in);
        const cv::Mat bg = ~near;
        false_hit += cv::countNonZero(skin & bg), background += cv::countNonZero(bg);
      }
      const double recall = hit / inner, fpr = false_hit / background;
      std::printf("  skin model %-22s %-13s face recall %.2f, background rate %.3f\n", balance ? "shades-of-grey + CrCb" : "CrCb box only",
                  lighting.name, recall, fpr);
      if (balance) {                                          // the chosen model: holds in every lighting
        EXPECT_GE(recall, 0.80) << lighting.name;             // measured 0.83–0.96
        EXPECT_LE(fpr, 0.20) << lighting.name;                // measured 0.156–0.195
      } else if (std::string(lighting.name) != "daylight") {  // without the white balance a warm cast floods the background
        EXPECT_GE(fpr, 0.5) << lighting.name;                 // measured 0.51–0.65
      }
    }
  }
}

// The strongest proto-object "lies on a face" when its box centre is inside a labelled face box grown
// by a quarter of its size on each side. The claim, "in most images", is asserted for the
// photographs as taken; under the relit versions it holds in fewer, and their measured counts are
// floors that a change must not fall below.
TEST_F(VisionAccuracy, TheStrongestProtoObjectLiesOnAFaceInMostImagesInDaylight) {
  for (const auto& lighting : vision_test::lightings()) {
    int on_face = 0;
    std::string misses;
    for (const auto& li : images_) {
      NodeHarness h("proto_objects");
      h.feed("image", 0, vision_test::image_of(vision_test::relight(li.bgr, lighting)));
      h.run();
      const auto out = h.values<Detections>("objects");
      ASSERT_EQ(out.size(), 1u);
      const Detection* best = nullptr;
      for (const auto& d : out[0].items)
        if (!best || d.score > best->score) best = &d;
      bool hit = false;
      if (best) {
        const double u = best->box.x + best->box.width / 2, v = best->box.y + best->box.height / 2;
        for (const auto& f : li.faces)
          hit |= cv::Rect2d(f.x - f.width / 4, f.y - f.height / 4, 1.5 * f.width, 1.5 * f.height).contains({u, v});
      }
      on_face += hit;
      if (!hit) misses += " " + li.name;
    }
    std::printf("  strongest proto-object on a labelled face, %-13s %d of %zu images (missed:%s)\n", lighting.name, on_face, images_.size(),
                misses.c_str());
    // Measured: daylight 5 of 6, warm 3, dim_warm 2, tungsten_raw 2 (README.md says why).
    const std::map<std::string, int> measured{{"daylight", 5}, {"warm", 3}, {"dim_warm", 2}, {"tungsten_raw", 2}};
    EXPECT_GE(on_face, measured.at(lighting.name)) << lighting.name;
    if (std::string(lighting.name) == "daylight") {
      EXPECT_GT(2 * on_face, static_cast<int>(images_.size())) << "not in most images";
    }
  }
}

}  // namespace
}  // namespace percept
