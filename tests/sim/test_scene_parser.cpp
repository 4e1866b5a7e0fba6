// Scene files: each class of problem is reported at its file:line:column with a message naming what
// is wrong, all at once, in file order; valid scenes resolve presets and head-relative placements to
// the positions geometry says. Every line:column below was counted by hand from the fixture (line 1
// is the text right after `R"yaml(`), never taken from the parser's output.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "scene/scene_parser.hpp"
#include "scene/simulation.hpp"
#include "scene_test_support.hpp"

namespace percept::scene {
namespace {

namespace fs = std::filesystem;
using test_support::CliResult;

using test_support::SceneTest;
using ::testing::HasSubstr;

class SceneParser : public SceneTest {
 protected:
  Diagnostics check(const std::string& text) {
    Diagnostics diag;
    scene_ = read_scene(write("scene.yaml", text), diag);
    return diag;
  }
  // Exactly one problem, at line:column, whose message holds every one of `parts`.
  static void expect_only(const Diagnostics& d, int line, int column, const std::vector<std::string>& parts) {
    SCOPED_TRACE(d.format());
    ASSERT_EQ(d.size(), 1u);
    const Diagnostic& x = d.items()[0];
    EXPECT_EQ(x.where.line, line);
    EXPECT_EQ(x.where.column, column);
    EXPECT_THAT(x.where.file, HasSubstr("scene.yaml"));
    for (const auto& p : parts) EXPECT_THAT(x.message, HasSubstr(p));
  }
  Scene scene_;
};

TEST_F(SceneParser, UnknownTopLevelKeyGetsADidYouMean) {
  expect_only(check(R"yaml(scene: s
room: {size: [6, 5, 3], t60: 0.4}
head: {position: [3, 2, 1.2]}
peeple: []
)yaml"),
              4, 1, {"unknown key 'peeple'", "did you mean 'people'?"});
}

TEST_F(SceneParser, DuplicateKeyIsReportedAtTheSecondOne) {
  expect_only(check(R"yaml(scene: s
room: {size: [6, 5, 3], t60: 0.4}
head: {position: [3, 2, 1.2]}
room: {size: [1, 1, 1], t60: 0.4}
)yaml"),
              4, 1, {"duplicate key 'room'"});
}

TEST_F(SceneParser, RoomSizeWithTwoNumbersIsReportedAtTheList) {
  const Diagnostics d = check(R"yaml(scene: s
room: {size: [6, 5], t60: 0.4}
head: {position: [3, 2, 1.2]}
)yaml");
  // The head cannot be checked against a room without a size, so only the size is reported.
  expect_only(d, 2, 14, {"the room size must be a list of 3 numbers, got 2"});
}

TEST_F(SceneParser, UnknownT60FormulaSuggestsTheNearestOne) {
  expect_only(check(R"yaml(scene: s
room: {size: [6, 5, 3], t60: 0.4, t60_formula: eyrring}
head: {position: [3, 2, 1.2]}
)yaml"),
              2, 48, {"unknown T60 formula 'eyrring'", "did you mean 'eyring'?"});
}

TEST_F(SceneParser, PersonOutsideTheRoomIsReportedAtTheirPosition) {
  expect_only(check(R"yaml(scene: s
room: {size: [6, 5, 3], t60: 0.4}
head: {position: [3, 2, 1.2]}
people:
  - name: a
    position: [7, 2, 1.2]
)yaml"),
              6, 15, {"outside the room of 6 × 5 × 3 m"});
}

TEST_F(SceneParser, HeadRelativePlacementOutsideTheRoomIsReportedToo) {
  // 4 m to the head's left (azimuth 180°) from x = 3 is x = −1.
  expect_only(check(R"yaml(scene: s
room: {size: [6, 5, 3], t60: 0.4}
head: {position: [3, 2, 1.2]}
people:
  - name: a
    position: {azimuth: 180, distance: 4}
)yaml"),
              6, 15, {"the person's mouth at (-1.000, 2.000, 1.200) m is outside the room"});
}

TEST_F(SceneParser, TargetWhoSpeaksWithinTheFirstSecondIsAnError) {
  expect_only(check(R"yaml(scene: s
room: {size: [6, 5, 3], t60: 0.4}
head: {position: [3, 2, 1.2]}
people:
  - name: a
    target: true
    position: {azimuth: 90, distance: 1.5}
    utterances:
      - {start: 0.5, file: x.wav}
)yaml"),
              9, 9, {"starts speaking at 0.5 s", "at least 1 s"});
}

TEST_F(SceneParser, WaypointTimesMustIncrease) {
  expect_only(check(R"yaml(scene: s
room: {size: [6, 5, 3], t60: 0.4}
head: {position: [3, 2, 1.2]}
people:
  - name: a
    trajectory:
      - {t: 0, position: [1, 4, 1.2]}
      - {t: 0, position: [2, 4, 1.2]}
)yaml"),
              8, 13, {"waypoint times must increase"});
}

TEST_F(SceneParser, NoiseTypeSpecificKeysAreChecked) {
  // `talkers` belongs to babble, not to sensor noise.
  expect_only(check(R"yaml(scene: s
room: {size: [6, 5, 3], t60: 0.4}
head: {position: [3, 2, 1.2]}
noise:
  - {type: sensor, level_db: -60, talkers: 3}
)yaml"),
              5, 35, {"unknown key 'talkers' in a sensor noise source"});
}

TEST_F(SceneParser, SnrWithoutATargetSpeakerIsAnError) {
  expect_only(check(R"yaml(scene: s
room: {size: [6, 5, 3], t60: 0.4}
head: {position: [3, 2, 1.2]}
duration: 2
noise:
  - {type: sensor, snr_db: 20}
)yaml"),
              6, 5, {"sets `snr_db`, but no target speaker speaks"});
}

TEST_F(SceneParser, EveryProblemIsReportedAtOnceInFileOrder) {
  const Diagnostics d = check(R"yaml(scene: s
room: {size: [6, 5, 3], t60: -1}
head: {position: [3, 2, 1.2], yaw: left}
microphones: {preset: robot_hed}
)yaml");
  SCOPED_TRACE(d.format());
  ASSERT_EQ(d.size(), 3u);
  const std::string text = d.format();
  const auto t60 = text.find(":2:30: error: the T60 must be within 0-5 s");
  const auto yaw = text.find(":3:36: error: the head yaw (deg) must be a finite number, got 'left'");
  const auto preset = text.find(":4:23: error: unknown microphone preset 'robot_hed'; did you mean 'robot_head'?");
  ASSERT_NE(t60, std::string::npos);
  ASSERT_NE(yaw, std::string::npos);
  ASSERT_NE(preset, std::string::npos);
  EXPECT_LT(t60, yaw);
  EXPECT_LT(yaw, preset);
  EXPECT_THAT(text, HasSubstr("3 errors"));
}

TEST_F(SceneParser, SyntaxErrorIsReportedWithAPosition) {
  const Diagnostics d = check("scene: s\nroom: {size: [6, 5, 3], t60: 0.4\nhead: {position: [3, 2, 1.2]}\n");
  SCOPED_TRACE(d.format());
  ASSERT_EQ(d.size(), 1u);
  EXPECT_THAT(d.items()[0].message, HasSubstr("YAML syntax error"));
  EXPECT_GT(d.items()[0].where.line, 0);
}

TEST_F(SceneParser, MissingVoiceFileIsReportedAtTheUtteranceWhenSimulating) {
  const Diagnostics d = check(R"yaml(scene: s
room: {size: [6, 5, 3], t60: 0}
head: {position: [3, 2, 1.2]}
people:
  - name: a
    position: {azimuth: 90, distance: 1.5}
    utterances:
      - {start: 1.5, file: no_such_voice.wav}
)yaml");
  ASSERT_TRUE(d.empty()) << d.format();
  try {
    simulate(scene_, 1);
    FAIL() << "a missing voice file must be an error";
  } catch (const InvalidScene& e) {
    const Diagnostics& x = e.diagnostics();
    ASSERT_EQ(x.size(), 1u) << x.format();
    EXPECT_EQ(x.items()[0].where.line, 8);
    EXPECT_EQ(x.items()[0].where.column, 9);
    EXPECT_THAT(x.items()[0].message, HasSubstr("no_such_voice.wav"));
    EXPECT_THAT(x.items()[0].fix, HasSubstr("relative to the scene file"));
  }
}

TEST_F(SceneParser, RobotHeadPresetPutsLeftThenRightOnTheTurnedHeadsXAxis) {
  const Diagnostics d = check(R"yaml(scene: s
room: {size: [6, 5, 3], absorption: 0.5}
head: {position: [3, 2, 1.2], yaw: 90}
)yaml");
  ASSERT_TRUE(d.empty()) << d.format();
  // Yaw 90°: the head looks along the room's −x axis, so its right (+x) is the room's +y.
  const auto mics = scene_.microphone_positions();
  ASSERT_EQ(mics.size(), 2u);
  EXPECT_EQ(scene_.microphones.names, (std::vector<std::string>{"left", "right"}));
  EXPECT_NEAR(mics[0].x, 3.0, 1e-12);
  EXPECT_NEAR(mics[0].y, 2.0 - 0.0675, 1e-12);
  EXPECT_NEAR(mics[1].y, 2.0 + 0.0675, 1e-12);
  EXPECT_NEAR(mics[1].z, 1.2, 1e-12);
  EXPECT_NEAR(acoustics::distance(mics[0], mics[1]), 0.135, 1e-12);
}

TEST_F(SceneParser, SquareArrayPresetHasFourCornersOfTheGivenSide) {
  const Diagnostics d = check(R"yaml(scene: s
room: {size: [6, 5, 3], t60: 0.3}
head: {position: [3, 2, 1.2]}
microphones: {preset: square_4, spacing: 0.1}
)yaml");
  ASSERT_TRUE(d.empty()) << d.format();
  const auto& p = scene_.microphones.positions;
  ASSERT_EQ(p.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(acoustics::distance(p[i], p[(i + 1) % 4]), 0.1, 1e-12) << "side " << i;
    EXPECT_NEAR(acoustics::distance(p[i], p[(i + 2) % 4]), 0.1 * std::sqrt(2.0), 1e-12) << "diagonal " << i;
  }
  EXPECT_LT(p[0].x, p[1].x) << "channels 0 and 1 are the front pair, left then right";
  EXPECT_GT(p[0].y, 0);
  EXPECT_GT(p[1].y, 0);
}

TEST_F(SceneParser, HeadRelativePlacementIsTheAzimuthInTheHeadFrame) {
  const Diagnostics d = check(R"yaml(scene: s
room: {size: [6, 5, 3], t60: 0.3}
head: {position: [3, 2, 1.2], yaw: 30}
people:
  - name: a
    position: {azimuth: 45, distance: 2, height: 0.25}
)yaml");
  ASSERT_TRUE(d.empty()) << d.format();
  // Azimuth 45° in a head turned 30° counter-clockwise points along room angle 45° + 30° from +x.
  const Vec3 p = scene_.people[0].trajectory[0].position;
  const double a = 75.0 * std::numbers::pi / 180.0;
  EXPECT_NEAR(p.x, 3.0 + 2.0 * std::cos(a), 1e-12);
  EXPECT_NEAR(p.y, 2.0 + 2.0 * std::sin(a), 1e-12);
  EXPECT_NEAR(p.z, 1.45, 1e-12);
}

TEST_F(SceneParser, ShippedExampleScenesAreValid) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(PERCEPT_SOURCE_DIR) / "config" / "scenes")) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string name = entry.path().filename().string();
    Diagnostics d;
    const Scene s = read_scene(entry.path(), d);
    EXPECT_TRUE(d.empty()) << name << "\n" << d.format();
    EXPECT_FALSE(s.people.empty()) << name;
    ++count;
  }
  EXPECT_GE(count, 17) << "the part 1 examples and the speaker presets";
}

TEST_F(SceneParser, CeilingSectionsAreReadWithTheirValues) {
  const Diagnostics d = check(R"yaml(scene: s
duration: 5
room: {size: [6, 5, 3]}
ceiling_camera: {image_size: [320, 240], fps: 10, height: 2.8, position: [3, 2], horizontal_fov: 100, fisheye: [0.1, 0, 0, 0]}
floor: {texture: aloe, tile: 2}
furniture: [{name: t, shape: round, position: [1, 1], size: [1, 0.5], height: 0.7, colour: [1, 2, 3], moves: [{t: 2, yaw: 45}]}]
people:
  - {name: p, trajectory: [{t: 0, position: [1, 2]}, {t: 3, position: [2, 2], posture: sitting, facing: 45}]}
robot: {start: {u: 10, v: 20, heading: 30}, radius: 0.3, height: 0.5, commands: [{t: 0, speed: 0.1, turn_rate: 0.2}]}
light_switches: [{t: 1, lighting: night}]
)yaml");
  ASSERT_TRUE(d.empty()) << d.format();
  EXPECT_FALSE(scene_.has_audio());
  ASSERT_TRUE(scene_.ceiling.has_value());
  const CeilingScene& c = *scene_.ceiling;
  EXPECT_EQ(c.camera.width, 320);
  EXPECT_EQ(c.camera.fps, 10);
  EXPECT_EQ(c.camera.height, 2.8);
  EXPECT_EQ(c.camera.fisheye->at(0), 0.1);
  EXPECT_EQ(c.floor.texture, "aloe");
  ASSERT_EQ(c.furniture.size(), 1u);
  ASSERT_EQ(c.furniture[0].placements.size(), 2u);
  EXPECT_EQ(c.furniture[0].placements[1].x, 1.0) << "a move keeps what it does not change";
  EXPECT_EQ(c.furniture[0].placements[1].yaw_deg, 45.0);
  EXPECT_EQ(scene_.people[0].trajectory[0].position.z, 1.5) << "a floor point places a 1.7-m person's mouth";
  EXPECT_EQ(scene_.people[0].trajectory[1].pose.posture, Posture::kSitting);
  EXPECT_EQ(scene_.people[0].trajectory[1].pose.facing_deg, std::optional<double>(45.0));
  ASSERT_TRUE(c.robot.has_value());
  EXPECT_EQ(c.robot->start_pixel->at(1), 20.0);
  EXPECT_EQ(c.robot->commands.at(0).turn_rate, 0.2);
  ASSERT_EQ(c.light_switches.size(), 1u);
  EXPECT_EQ(c.light_switches[0].lighting.preset, "night");
}

TEST_F(SceneParser, WallsThatBarelyAbsorbAreRefusedLikeAT60BeyondFiveSeconds) {
  // 1% absorption in a 6 × 5 × 3 m room reverberates for over 10 s (image lattice), beyond `t60`'s 5 s.
  expect_only(check(R"yaml(scene: s
room: {size: [6, 5, 3], absorption: 0.01}
head: {position: [3, 2, 1.2]}
)yaml"),
              2, 37, {"these walls give a T60 of", "at most 5 s"});
  expect_only(check(R"yaml(scene: s
room: {size: [6, 5, 3], absorption: {x0: 0, x1: 0, y0: 0.3, y1: 0.3, floor: 0.3, ceiling: 0.3}}
head: {position: [3, 2, 1.2]}
)yaml"),
              2, 37, {"never let the sound die away"});
}

TEST_F(SceneParser, ASpeedOfSoundOutsideAirsIsRefused) {
  expect_only(check(R"yaml(scene: s
room: {size: [6, 5, 3], t60: 0.4}
head: {position: [3, 2, 1.2]}
speed_of_sound: 0.01
)yaml"),
              4, 17, {"the speed of sound must be within 300-400 m/s"});
}

TEST_F(SceneParser, AnUtteranceBeyondTheLongestSceneOrShorterThanAFrameIsRefused) {
  expect_only(check(R"yaml(scene: s
room: {size: [6, 5, 3], t60: 0.4}
head: {position: [3, 2, 1.2]}
people:
  - name: a
    target: true
    position: {azimuth: 90, distance: 1.5}
    utterances:
      - {start: 20000, file: x.wav}
)yaml"),
              9, 17, {"starts at 20000 s; a scene lasts at most 3600 s"});
  expect_only(check(R"yaml(scene: s
room: {size: [6, 5, 3], t60: 0.4}
head: {position: [3, 2, 1.2]}
people:
  - name: a
    target: true
    position: {azimuth: 90, distance: 1.5}
    utterances:
      - {start: 1.5, duration: 0.001, file: x.wav}
)yaml"),
              9, 32, {"an utterance must last at least 0.01 s"});
}

TEST_F(SceneParser, AnEmptyBabbleFileIsAnErrorNotADroppedTalker) {
  expect_only(check(R"yaml(scene: s
room: {size: [6, 5, 3], t60: 0.4}
head: {position: [3, 2, 1.2]}
noise:
  - {type: babble, level_db: -30, files: [""]}
)yaml"),
              5, 43, {"a speech recording is an empty path"});
}

TEST_F(SceneParser, UtterancesInASceneWithoutMicrophonesAreRefusedInAnyForm) {
  expect_only(check(R"yaml(scene: s
duration: 5
room: {size: [6, 5, 3]}
ceiling_camera: {image_size: [320, 240], fps: 10, height: 2.8, position: [3, 2], horizontal_fov: 100}
people:
  - name: p
    trajectory: [{t: 0, position: [1, 2]}]
    utterances: hello
)yaml"),
              8, 17, {"nobody hears an utterance"});
}

TEST_F(SceneParser, ABackgroundFileThatIsNoImageIsRefusedAtItsKey) {
  write("notimage.png", "this is text\n");
  expect_only(check(R"yaml(scene: s
room: {size: [6, 5, 3], t60: 0.4}
head: {position: [3, 2, 1.2]}
camera: {image_size: [640, 480], fps: 30}
background: notimage.png
)yaml"),
              5, 13, {"is not an image OpenCV can read"});
}

}  // namespace
}  // namespace percept::scene
