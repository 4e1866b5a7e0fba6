// The recorder and player nodes with the real io plugin: a replay reproduces what was recorded
// (re-recording a replay gives the same file byte for byte, whatever the thread count), paced replay
// follows the timestamps, and damaged files, wrong types and unknown names are reported.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <optional>

#include "percept/harness.hpp"
#include "percept/recording.hpp"
#include "pipeline_runner.hpp"

namespace percept {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::read_file;

struct NoSerializer {
  void describe(FieldWriter&) const {}
};

}  // namespace
}  // namespace percept

PERCEPT_MESSAGE_TYPE(percept::NoSerializer, "NoSerializer", "a test type that cannot be recorded");

namespace percept {
namespace {

class RecorderPlayer : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1); }
  void SetUp() override { dir_ = testing::fresh_temp_dir("recording"); }
  void TearDown() override {
    if (!HasFailure()) std::filesystem::remove_all(dir_);
  }

  // Flags on "a" every 10 ms from 0 to 90 ms; events on "b" at 5, 30 and 31 ms; "c" never had a packet.
  std::string write_flags_and_events(const std::string& name = "fe.prec") {
    const std::string path = (dir_ / name).string();
    RecordingWriter w(path);
    // Declared as the recorder declares them: each before its first packet.
    const auto a = w.add_stream("a", "Flag", 1);
    std::optional<std::uint32_t> b;
    std::vector<std::pair<Timestamp, int>> order;
    for (int i = 0; i < 10; ++i) order.emplace_back(i * 10'000'000, 0);
    for (Timestamp t : {5'000'000, 30'000'000, 31'000'000}) order.emplace_back(t, 1);
    std::stable_sort(order.begin(), order.end());
    for (auto [t, s] : order) {
      if (s == 0) w.write(a, Packet::make(t, Flag{(t / 10'000'000) % 2 == 0}));
      if (s == 1 && !b) b = w.add_stream("b", "Event", 1);
      if (s == 1) w.write(*b, Packet::make(t, Event{"e", std::to_string(t)}));
    }
    w.add_stream("c", "", 0);
    w.finish(CloseReason::kEndOfStream);
    return path;
  }

  std::filesystem::path dir_;
};

std::vector<Timestamp> times(const std::vector<Packet>& packets) {
  std::vector<Timestamp> out;
  for (const auto& p : packets) out.push_back(p.timestamp());
  return out;
}

TEST_F(RecorderPlayer, PlayerEmitsEachStreamWithItsTimestampsAndTypes) {
  NodeHarness h("player", {{"path", write_flags_and_events()}});
  h.run();
  const auto& flags = h.outputs("out0");
  ASSERT_EQ(flags.size(), 10u);
  EXPECT_EQ(flags[3].timestamp(), 30'000'000);
  EXPECT_FALSE(flags[3].get<Flag>().value);
  EXPECT_THAT(times(h.outputs("out1")), ElementsAre(5'000'000, 30'000'000, 31'000'000));
  EXPECT_EQ(h.outputs("out1")[2].get<Event>().detail, "31000000");
  EXPECT_TRUE(h.outputs("out2").empty()) << "stream c never had a packet";
  EXPECT_TRUE(h.outputs("out3").empty());
}

TEST_F(RecorderPlayer, StreamsChoosesAndOrdersTheOutputs) {
  NodeHarness h("player", {{"path", write_flags_and_events()}, {"streams", "[b, a]"}, {"types", "[Event, Flag]"}});
  h.run();
  EXPECT_EQ(h.outputs("out0").size(), 3u);
  EXPECT_EQ(h.outputs("out1").size(), 10u);
}

TEST_F(RecorderPlayer, UnknownStreamsAndWrongTypesFailBeforeAnyPacket) {
  const std::string path = write_flags_and_events();
  try {
    NodeHarness("player", {{"path", path}, {"streams", "[a, nope]"}}).run();
    FAIL();
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("has no stream 'nope'; its streams are 'a', 'b', 'c'"));
  }
  try {
    NodeHarness("player", {{"path", path}, {"types", "[Event]"}}).run();
    FAIL();
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("stream 'a' of '" + path + "' holds Flag, but types expects Event on 'out0'"));
  }
  EXPECT_THROW(NodeHarness("player", {{"path", (dir_ / "missing.prec").string()}}).run(), RunError);
}

TEST_F(RecorderPlayer, ReRecordingAReplayGivesTheSameFile) {
  const std::string original = write_flags_and_events();
  for (int threads : {1, 3}) {
    SCOPED_TRACE(threads);
    const auto copy = dir_ / ("copy" + std::to_string(threads) + ".prec");
    testing::run_yaml(fmt::format(R"(
pipeline: rerecord
nodes:
  play: {{type: player, params: {{path: "{}"}}}}
  rec:
    type: recorder
    inputs: {{in0: play.out0, in1: play.out1, in2: play.out2}}
    params: {{path: "{}", names: [a, b, c]}}
)",
                                  original, copy.string()),
                      threads);
    EXPECT_EQ(read_file(copy), read_file(original));
  }
}

TEST_F(RecorderPlayer, ARecordedPipelineReplaysToTheSameCsv) {
  const auto rec = dir_ / "tone.prec";
  auto live = testing::run_yaml(fmt::format(R"(
pipeline: live
nodes:
  tone: {{type: synthetic_source, params: {{duration: 0.5, frame: 700, channels: 3}}}}
  thin: {{type: throttle, inputs: {{in: tone.frames}}, params: {{period: 0.1}}}}
  all: {{type: csv_sink, inputs: {{in: tone.frames}}, params: {{path: "${{out}}/all.csv"}}}}
  some: {{type: csv_sink, inputs: {{in: thin.out}}, params: {{path: "${{out}}/some.csv"}}}}
  rec:
    type: recorder
    inputs: {{in0: tone.frames, in1: thin.out}}
    params: {{path: "{}", names: [audio, thinned]}}
)",
                                            rec.string()));
  auto replay = testing::run_yaml(fmt::format(R"(
pipeline: replay
nodes:
  play: {{type: player, params: {{path: "{}", streams: [audio, thinned], types: [AudioFrame, AudioFrame]}}}}
  all: {{type: csv_sink, inputs: {{in: play.out0}}, params: {{path: "${{out}}/all.csv"}}}}
  some: {{type: csv_sink, inputs: {{in: play.out1}}, params: {{path: "${{out}}/some.csv"}}}}
)",
                                              rec.string()),
                                  2);
  ASSERT_FALSE(live.files["all.csv"].empty());
  EXPECT_EQ(replay.files["all.csv"], live.files["all.csv"]);
  EXPECT_EQ(replay.files["some.csv"], live.files["some.csv"]);
}

TEST_F(RecorderPlayer, PacedReplayFollowsTheTimestamps) {
  const std::string path = write_flags_and_events();  // spans 90 ms
  auto wall = [&](const std::string& rate) {
    const auto start = std::chrono::steady_clock::now();
    NodeHarness h("player", {{"path", path}, {"rate", rate}});
    h.run();
    EXPECT_EQ(h.outputs("out0").size(), 10u);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  (void)wall("0");  // loads the plugin and the file into the caches before anything is timed
  const double real_time = wall("1"), half_speed = wall("0.5"), fast = wall("0");
  EXPECT_GE(real_time, 0.090);
  // Relative to the unpaced run, so that loading the plugin on a slow (sanitized, loaded) machine
  // does not count as pacing.
  EXPECT_LT(real_time, fast + 0.5);
  EXPECT_GE(half_speed, 0.180);
  EXPECT_LT(fast, real_time);
}

TEST_F(RecorderPlayer, ACutShortRecordingReplaysUpToItsLastCompletePacket) {
  const std::string path = write_flags_and_events();
  std::string bytes = read_file(path);
  RecordingReader reader(path);
  RecordedPacket p;
  std::uint64_t seventh_end = 0;
  for (int i = 0; i < 7 && reader.next(p); ++i) seventh_end = reader.position();
  const std::string cut = (dir_ / "cut.prec").string();
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, seventh_end + 3);  // 3 bytes into the 8th record
  NodeHarness h("player", {{"path", cut}});
  h.run();
  EXPECT_EQ(h.outputs("out0").size() + h.outputs("out1").size(), 7u);
}

TEST_F(RecorderPlayer, RecorderRefusesTypesWithoutSerializerAndDuplicateNames) {
  NodeHarness h("recorder", {{"path", (dir_ / "x.prec").string()}});
  h.feed("in0", 0, NoSerializer{});
  try {
    h.run();
    FAIL();
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("input 'in0' carries NoSerializer, which has no serializer"));
  }
  NodeHarness dup("recorder", {{"path", (dir_ / "y.prec").string()}, {"names", "[x, x]"}});
  dup.feed("in0", 0, Flag{});
  dup.feed("in1", 0, Flag{});
  EXPECT_THROW(dup.run(), RunError);
}

TEST_F(RecorderPlayer, RecorderNamesStreamsAndClosesTheFile) {
  const auto path = dir_ / "named.prec";
  NodeHarness h("recorder", {{"path", path.string()}, {"names", "[flags]"}});
  for (int i = 0; i < 4; ++i) h.feed("in0", i * 1000, Flag{i % 2 == 0});
  h.feed("in3", 1500, Event{"a", "b"});
  h.run();
  RecordingReader reader(path.string());
  RecordedPacket p;
  std::vector<std::string> streams;
  while (reader.next(p)) streams.push_back(p.stream->name);
  EXPECT_THAT(streams, ElementsAre("flags", "flags", "in3", "flags", "flags"));
  EXPECT_EQ(reader.end(), RecordingEnd::kEndRecord);
  EXPECT_EQ(reader.end_reason(), CloseReason::kEndOfStream);
}

}  // namespace
}  // namespace percept
