// The head camera (plugins/sim/scene/head_camera.hpp): faces land where pinhole geometry puts them,
// in_view flips at the image edge, the view follows the pan, night is 20-30% of the day's light,
// occluders hide the fraction asked, frames are byte-identical for a seed, bad scene input is
// reported at file:line:column, and OpenCV's Haar detector finds the rendered faces. Expectations
// come from the geometry computed here (a pinhole from the scene's numbers), from pixel
// differences, or from OpenCV's detector, never from the renderer's own bookkeeping alone.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <opencv2/videoio.hpp>
#include <set>
#include <sstream>

#include "percept/harness.hpp"
#include "percept/messages/actuator_commands.hpp"
#include "percept/messages/image.hpp"
#include "scene/head_camera.hpp"
#include "scene/image_library.hpp"
#include "scene/recording.hpp"
#include "scene/scene_parser.hpp"
#include "scene_test_support.hpp"

namespace percept::scene {
namespace {

namespace fs = std::filesystem;
using test_support::SceneTest;
using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;

bool have_photos() {
  return fs::exists(test_support::kData / "faces" / "images" / "2008_001009.jpg") &&
         fs::exists("/usr/share/doc/opencv-doc/examples/data/home.jpg");
}

#define REQUIRE_PHOTOS() \
  if (!have_photos()) GTEST_SKIP() << "the face photos (../shared/data/faces) or opencv-doc's samples are absent"

// A 640×480, 60° camera at the head centre (position [0, 0, 0]) so that the geometry below is plain.
std::string scene_text(const std::string& people, const std::string& extra = "", const std::string& lighting = "custom") {
  return "scene: cam\nseed: 5\nduration: 1.0\nroom: {size: [8, 8, 3], t60: 0}\nhead: {position: [4, 1, 1.2]}\n"
         "camera: {image_size: [640, 480], fps: 30, horizontal_fov: 60, position: [0, 0, 0]}\n"
         "lighting: " +
         lighting + "\nbackground: {image: home}\npeople:\n" + people + extra;
}
std::string person(const std::string& name, double azimuth, double distance, const std::string& face = "astronaut") {
  return fmt::format("  - {{name: {}, position: {{azimuth: {}, distance: {}}}, appearance: {{face: {}, skin_tone: 1}}}}\n", name, azimuth,
                     distance, face);
}

// The pinhole by hand: fx = (W/2)/tan(30°), principal point ((W−1)/2, (H−1)/2), the face centre
// kFaceAbove above the mouth, head-frame azimuth = azimuth − pan.
struct Expected {
  double u, v, side;
};
Expected pinhole(double azimuth_deg, double distance, double pan_deg = 0) {
  const double fx = 320.0 / std::tan(30.0 * kPi / 180.0);
  const double a = (azimuth_deg - pan_deg) * kPi / 180.0;
  const double x = distance * std::cos(a), y = distance * std::sin(a), z = kFaceAbove;
  return {319.5 + fx * x / y, 239.5 - fx * z / y, fx * kFaceSize / y};
}

class HeadCamera : public SceneTest {
 protected:
  Scene load(const std::string& text) { return read_scene(write("scene.yaml", text)); }
};

TEST_F(HeadCamera, FaceBoxesInFacesCsvAreWhereThePinholeProjectsThePerson) {
  REQUIRE_PHOTOS();
  const Scene s = load(scene_text(person("alice", 80, 1.5) + person("bob", 100, 2.5, "voc_2008_001009_0")));
  write_recording(s, simulate(s, 5), 5, dir_ / "rec");
  const auto faces = test_support::read_csv_columns(dir_ / "rec" / "faces.csv");
  ASSERT_EQ(faces.at("frame").size(), 60u) << "two faces in each of 30 frames";
  for (std::size_t r = 0; r < faces.at("frame").size(); ++r) {
    const int id = std::stoi(faces.at("id")[r]);
    const Expected e = id == 1 ? pinhole(80, 1.5) : pinhole(100, 2.5);
    const double x = std::stod(faces.at("x")[r]), y = std::stod(faces.at("y")[r]), w = std::stod(faces.at("w")[r]),
                 h = std::stod(faces.at("h")[r]);
    EXPECT_NEAR(x + w / 2, e.u, 0.05) << "row " << r;
    EXPECT_NEAR(y + h / 2, e.v, 0.05) << "row " << r;
    EXPECT_NEAR(w, e.side, 0.05) << "row " << r;
    EXPECT_NEAR(h, e.side, 0.05) << "row " << r;
  }
  // The pixels agree: against the same room without alice, her pinhole box (shrunk by 2 px against the
  // blur at its edges) changed, and a box-sized patch beside it, on the side away from bob, did not.
  cv::VideoCapture cap((dir_ / "rec" / "video.avi").string());
  cv::Mat frame;
  ASSERT_TRUE(cap.read(frame));
  EXPECT_EQ(frame.cols, 640);
  EXPECT_EQ(frame.rows, 480);
  EXPECT_TRUE(fs::exists(dir_ / "rec" / "head_camera.yaml"));
  const cv::Mat with = HeadCameraRenderer(s, 5).render(0, 0).bgr;
  const cv::Mat without = HeadCameraRenderer(load(scene_text(person("bob", 100, 2.5, "voc_2008_001009_0"))), 5).render(0, 0).bgr;
  const Expected e = pinhole(80, 1.5);
  const cv::Rect box(static_cast<int>(e.u - e.side / 2) + 2, static_cast<int>(e.v - e.side / 2) + 2, static_cast<int>(e.side) - 4,
                     static_cast<int>(e.side) - 4);
  const auto mean_change = [&](const cv::Rect& r) {
    cv::Mat diff;
    cv::absdiff(with(r), without(r), diff);
    const cv::Scalar m = cv::mean(diff);
    return (m[0] + m[1] + m[2]) / 3;
  };
  const cv::Rect beside = box + cv::Point(3 * box.width, 0);
  ASSERT_LE(beside.br().x, with.cols);
  EXPECT_GT(mean_change(box), 20.0) << "the face is not where faces.csv puts it";
  EXPECT_LT(mean_change(beside), 3.0) << "the face spills beyond its box";
}

TEST_F(HeadCamera, InViewFlipsWhereTheFaceCentreLeavesTheImage) {
  REQUIRE_PHOTOS();
  // The left edge (u = 0) is at azimuth 90° + atan(319.5 / fx) = 119.96°; the right edge (u = 639) at 60.04°.
  const double edge = 90.0 + std::atan(319.5 / (320.0 / std::tan(30.0 * kPi / 180.0))) * 180.0 / kPi;
  for (const auto& [azimuth, expected] : std::vector<std::pair<double, std::string>>{
           {edge - 0.5, "1"}, {edge + 0.5, "0"}, {180 - edge + 0.5, "1"}, {180 - edge - 0.5, "0"}}) {
    SCOPED_TRACE(azimuth);
    const Scene s =
        load(scene_text(fmt::format("  - {{name: a, target: true, position: {{azimuth: {}, distance: 2.0}}, utterances: []}}\n", azimuth)));
    write_recording(s, simulate(s, 5), 5, dir_ / "rec");
    const auto truth = test_support::read_csv_columns(dir_ / "rec" / "truth.csv");
    ASSERT_EQ(truth.at("in_view").size(), 30u);
    for (const auto& cell : truth.at("in_view")) EXPECT_EQ(cell, expected);
    auto faces = test_support::read_csv_columns(dir_ / "rec" / "faces.csv");
    EXPECT_EQ(faces["frame"].size(), expected == "1" ? 30u : 0u);
  }
}

TEST_F(HeadCamera, ViewFollowsTheHeadPan) {
  REQUIRE_PHOTOS();
  const Scene s = load(scene_text(person("alice", 90, 2.0)));
  HeadCameraRenderer r(s, 5);
  const HeadFrame straight = r.render(0, 0.0), turned = r.render(0, 12.0);
  ASSERT_EQ(straight.faces.size(), 1u);
  ASSERT_EQ(turned.faces.size(), 1u);
  EXPECT_NEAR(straight.faces[0].u, pinhole(90, 2.0).u, 1e-6);
  EXPECT_NEAR(turned.faces[0].u, pinhole(90, 2.0, 12.0).u, 1e-6) << "turning left moves the person right in the image";
  EXPECT_GT(turned.faces[0].u, straight.faces[0].u + 100);
  // The room turns with it: the patch of background left of the person at pan 0 is found again,
  // at pan 12°, fx·tan 12° ≈ 118 px to the right (the best of every horizontal shift 0-200 px).
  cv::Mat a, b;
  cv::cvtColor(straight.bgr, a, cv::COLOR_BGR2GRAY);
  cv::cvtColor(turned.bgr, b, cv::COLOR_BGR2GRAY);
  const double expected = 554.256 * std::tan(12.0 * kPi / 180.0);
  const cv::Rect patch(100, 130, 100, 60);  // the building left of the person
  int best = -1;
  double best_cost = 1e18;
  for (int shift = 0; shift <= 200; ++shift) {
    const double cost = cv::norm(a(patch), b(patch + cv::Point(shift, 0)), cv::NORM_L1);
    if (cost < best_cost) {
      best_cost = cost;
      best = shift;
    }
  }
  EXPECT_NEAR(best, expected, 3.0) << "the background moved " << best << " px";
}

// The node on simulated time: its frames are the renderer's for the scene's seed, at the scene's
// pan until a pan is reported through the `head_pan` back-edge, then at that absolute pan (not the
// scene's plus it).
TEST_F(HeadCamera, SimHeadCameraNodeRendersTheSceneAtThePanItIsSent) {
  REQUIRE_PHOTOS();
  setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1);
  std::string text = scene_text(person("alice", 90, 2.0));
  text.replace(text.find("head: {position: [4, 1, 1.2]}"), 29, "head: {position: [4, 1, 1.2], pan: 30}");
  const fs::path file = write("scene.yaml", text);
  const Scene s = read_scene(file);
  ASSERT_EQ(s.head.pan_deg, 30.0);
  for (const double sent : {30.0, 18.0}) {
    NodeHarness h("sim_head_camera", {{"scene", file.string()}, {"duration", "0.2"}});
    h.back_edge("head_pan");
    h.feed("head_pan", 0, HeadCommand{sent, 0.0, 90.0});
    h.run();
    const auto& frames = h.outputs("image");
    ASSERT_EQ(frames.size(), 6u) << "0.2 s at 30 fps";
    HeadCameraRenderer renderer(s, 5);
    for (std::size_t k = 0; k < frames.size(); ++k) {
      EXPECT_EQ(frames[k].timestamp(), renderer.frame_time(static_cast<std::int64_t>(k)));
      // Frame 0, at t = 0, comes before the report stamped 0 (a back-edge delivers what came
      // strictly before): the scene's pan.
      const cv::Mat expected = renderer.render(static_cast<std::int64_t>(k), k == 0 ? 30.0 : sent).bgr;
      EXPECT_EQ(cv::norm(frames[k].get<Image>().pixels.clone(), expected, cv::NORM_INF), 0.0) << "pan " << sent << ", frame " << k;
    }
  }
}

// docs/scenes.md: the speaker data set's splits share no face, background, utterance or seed.
TEST_F(HeadCamera, SpeakerDatasetKeepsItsSplitsApart) {
  REQUIRE_PHOTOS();
  const auto r = percept(fmt::format("simulate --dataset speaker --quick --jobs 2 --out '{}'", (dir_ / "ds").string()));
  ASSERT_EQ(r.code, 0) << show(r);
  const auto index = test_support::read_csv_columns(dir_ / "ds" / "index.csv");
  ASSERT_EQ(index.at("split").size(), 44u) << "the documented --quick size";
  std::map<std::string, std::map<std::string, std::set<std::string>>> used;  // split -> what -> values
  for (std::size_t i = 0; i < index.at("split").size(); ++i) {
    const std::string split = index.at("split")[i];
    const fs::path rec = dir_ / "ds" / split / index.at("recording")[i];
    for (const char* file : {"audio.wav", "video.avi", "truth.csv", "faces.csv", "head_camera.yaml", "conditions.json"})
      EXPECT_TRUE(fs::exists(rec / file)) << rec / file;
    used[split]["face"].insert(index.at("face")[i]);
    used[split]["background"].insert(index.at("background")[i]);
    used[split]["seed"].insert(test_support::json_field(test_support::slurp(rec / "conditions.json"), "seed"));
    std::istringstream scene(test_support::slurp(rec / "scene.yaml"));
    for (std::string line; std::getline(scene, line);)
      if (const auto at = line.find("/speech/"); at != std::string::npos)
        used[split]["utterance"].insert(line.substr(at, line.find(',', at) - at));
  }
  ASSERT_EQ(used.size(), 3u);
  for (const auto& [a, mine] : used)
    for (const auto& [b, theirs] : used) {
      if (a >= b) continue;
      for (const auto& [what, values] : mine) {
        EXPECT_FALSE(values.empty()) << a << " " << what;
        for (const auto& v : values) EXPECT_FALSE(theirs.at(what).contains(v)) << a << " and " << b << " share the " << what << " " << v;
      }
    }
}

TEST_F(HeadCamera, NightIsTwentyToThirtyPercentOfTheDaysLight) {
  REQUIRE_PHOTOS();
  const std::string people = person("alice", 85, 1.8);
  const Scene day = load(scene_text(people, "", "{preset: custom}"));
  const Scene night = load(scene_text(people, "", "night"));
  HeadCameraRenderer d(day, 5), n(night, 5);
  cv::Mat gd, gn;
  cv::cvtColor(d.render(3, 0).bgr, gd, cv::COLOR_BGR2GRAY);
  const cv::Mat night_frame = n.render(3, 0).bgr;
  cv::cvtColor(night_frame, gn, cv::COLOR_BGR2GRAY);
  const double ratio = cv::mean(gn)[0] / cv::mean(gd)[0];
  EXPECT_GE(ratio, 0.20);
  EXPECT_LE(ratio, 0.30);
  // Visible sensor noise: frame-to-frame differences of a static night scene have σ ≈ 5·√2 levels.
  cv::Mat a, b, diff;
  n.render(4, 0).bgr.convertTo(a, CV_32F);
  night_frame.convertTo(b, CV_32F);
  cv::subtract(a, b, diff);
  cv::Scalar mean, stddev;
  cv::meanStdDev(diff.reshape(1), mean, stddev);
  EXPECT_GT(stddev[0], 4.0);
  std::printf("night/day mean luminance %.3f, night frame-difference sigma %.2f levels\n", ratio, stddev[0]);
}

TEST_F(HeadCamera, DayWindowSaturatesPartOfTheView) {
  REQUIRE_PHOTOS();
  HeadCameraRenderer r(load(scene_text(person("alice", 80, 1.8), "", "day")), 5);
  const HeadFrame f = r.render(0, 0);
  cv::Mat grey;
  cv::cvtColor(f.bgr, grey, cv::COLOR_BGR2GRAY);
  const double saturated = cv::countNonZero(grey >= 250) / static_cast<double>(grey.total());
  EXPECT_GT(saturated, 0.10) << "the window (30° × 40° of the view) saturates";
}

TEST_F(HeadCamera, OccluderHidesTheFractionOfTheFaceAsked) {
  REQUIRE_PHOTOS();
  for (const auto& [fraction, side] : std::vector<std::pair<double, std::string>>{{0.3, "left"}, {0.45, "bottom"}, {0.6, "right"}}) {
    SCOPED_TRACE(side);
    const std::string people = person("alice", 88, 1.5);
    const Scene open = load(scene_text(people));
    const Scene hidden =
        load(scene_text(people, fmt::format("occluders:\n  - {{person: alice, fraction: {}, side: {}}}\n", fraction, side)));
    HeadCameraRenderer a(open, 5), b(hidden, 5);
    const HeadFrame fa = a.render(2, 0), fb = b.render(2, 0);
    // The geometry's box (not the renderer's), shrunk by 2 px against the blur at its edges.
    const Expected e = pinhole(88, 1.5);
    const cv::Rect box(static_cast<int>(e.u - e.side / 2) + 2, static_cast<int>(e.v - e.side / 2) + 2, static_cast<int>(e.side) - 4,
                       static_cast<int>(e.side) - 4);
    cv::Mat diff;
    cv::absdiff(fa.bgr(box), fb.bgr(box), diff);
    cv::Mat grey;
    cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
    const double changed = cv::countNonZero(grey > 6) / static_cast<double>(box.area());
    EXPECT_GE(changed, 0.30 - 0.05);
    EXPECT_LE(changed, 0.60 + 0.05);
    EXPECT_NEAR(changed, fraction, 0.07);
  }
}

TEST_F(HeadCamera, SameSeedGivesByteIdenticalFramesAndVideo) {
  REQUIRE_PHOTOS();
  const Scene s = load(scene_text(person("alice", 70, 1.7) + person("bob", 100, 2.2, "messi"), "clutter: {count: 5}\n", "night"));
  write_recording(s, simulate(s, 9), 9, dir_ / "one");
  write_recording(s, simulate(s, 9), 9, dir_ / "two");
  EXPECT_EQ(test_support::slurp(dir_ / "one" / "video.avi"), test_support::slurp(dir_ / "two" / "video.avi"));
  EXPECT_EQ(test_support::slurp(dir_ / "one" / "faces.csv"), test_support::slurp(dir_ / "two" / "faces.csv"));
  HeadCameraRenderer a(s, 9), b(s, 9), c(s, 10);
  for (int k : {0, 7, 29}) {
    const cv::Mat fa = a.render(k, 0).bgr, fb = b.render(k, 0).bgr, fc = c.render(k, 0).bgr;
    EXPECT_EQ(cv::norm(fa, fb, cv::NORM_INF), 0.0) << "frame " << k;
    EXPECT_GT(cv::norm(fa, fc, cv::NORM_L1), 0.0) << "another seed draws other noise";
  }
}

TEST_F(HeadCamera, BadVisualSectionsAreReportedAtFileLineColumn) {
  Diagnostics d;
  (void)read_scene(write("scene.yaml", R"yaml(scene: bad
room: {size: [6, 5, 3], t60: 0.4}
head: {position: [3, 2, 1.2]}
camera: {image_size: [640, 480], fps: 500}
lighting: {preset: dusk}
background: {image: hom}
people:
  - name: alice
    position: {azimuth: 80, distance: 2}
    appearance: {face: astronot}
occluders:
  - {person: alise, fraction: 0.4}
)yaml"),
                   d);
  SCOPED_TRACE(d.format());
  ASSERT_EQ(d.size(), 5u);
  auto at = [&](std::size_t i, int line, int column, const std::string& text) {
    EXPECT_EQ(d.items()[i].where.line, line) << i;
    EXPECT_EQ(d.items()[i].where.column, column) << i;
    EXPECT_THAT(d.items()[i].message, HasSubstr(text)) << i;
  };
  const auto& items = d.items();
  std::vector<std::pair<int, int>> where;
  for (const auto& x : items) where.emplace_back(x.where.line, x.where.column);
  // In file order after sorting by position (the parser reads people before the camera sections).
  std::vector<std::size_t> order(items.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return where[a] < where[b]; });
  auto check = [&](std::size_t k, int line, int column, const std::string& text) { at(order[k], line, column, text); };
  check(0, 4, 39, "frame rate");
  check(1, 5, 20, "unknown lighting preset 'dusk'");
  check(2, 6, 21, "did you mean 'home'?");
  check(3, 10, 24, "did you mean 'astronaut'?");
  check(4, 12, 14, "no person is named 'alise'; did you mean 'alice'?");
}

// Daylight without the window (`custom`) is asserted; the day preset, whose window backlights and
// washes out faces near it (the seed: both localizers degrade in daylight), is measured and printed.
TEST_F(HeadCamera, HaarDetectorFindsMostUnoccludedDayFaces) {
  REQUIRE_PHOTOS();
  cv::CascadeClassifier haar("/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml");
  if (haar.empty()) GTEST_SKIP() << "opencv-data's Haar cascade is absent";
  const std::vector<std::string> faces = {"voc_2008_001009_0", "voc_2008_001009_1", "astronaut", "messi",
                                          "voc_2008_001322_0", "voc_2008_001322_2"};
  for (const std::string lighting : {"custom", "day"}) {
    int found = 0, total = 0;
    for (std::size_t i = 0; i < faces.size(); ++i)
      for (double azimuth : {68.0, 88.0, 110.0}) {
        const double distance = 1.2 + 0.15 * static_cast<double>(i % 4);
        HeadCameraRenderer r(load(scene_text(person("p", azimuth, distance, faces[i]), "", lighting)), 5);
        const HeadFrame f = r.render(0, 0);
        ASSERT_EQ(f.faces.size(), 1u);
        cv::Mat grey;
        cv::cvtColor(f.bgr, grey, cv::COLOR_BGR2GRAY);
        std::vector<cv::Rect> hits;
        haar.detectMultiScale(grey, hits, 1.1, 3, 0, cv::Size(24, 24));
        const cv::Rect2d truth(f.faces[0].x, f.faces[0].y, f.faces[0].w, f.faces[0].h);
        bool hit = false;
        for (const auto& h : hits) {
          const cv::Rect2d d(h);
          hit = hit || (truth & d).area() / (truth | d).area() >= 0.3;
        }
        found += hit ? 1 : 0;
        ++total;
        if (!hit) std::printf("%s: missed %s at %.0f deg, %.2f m\n", lighting.c_str(), faces[i].c_str(), azimuth, distance);
      }
    std::printf("Haar found %d of %d unoccluded faces with lighting %s (IoU >= 0.3)\n", found, total, lighting.c_str());
    if (lighting == "custom") {
      EXPECT_GE(found, (2 * total + 2) / 3) << "at least two thirds by daylight without the window";
    }
  }
}

}  // namespace
}  // namespace percept::scene
