// `percept record` and `percept info` as processes: recording streams of a shipped pipeline without
// editing it, describing the file, replaying it to the same CSV, and a recorder killed mid-run.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "percept/recording.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kToneDemo = std::string(PERCEPT_SOURCE_DIR) + "/pipelines/tone_demo.yaml";

struct Result {
  int code = -1;
  std::string out, err;
};

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class RecordCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("percept_record_cli_" + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  // Runs a shell command line in the temporary folder; `percept` (and $PERCEPT) is the CLI under test.
  Result Shell(const std::string& line) {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string command = "cd '" + dir_.string() + "' && PERCEPT='" + PERCEPT_CLI +
                                "' && percept() { env -u PERCEPT_PLUGIN_PATH \"$PERCEPT\" \"$@\"; }; { " + line + "; } >'" + out.string() +
                                "' 2>'" + err.string() + "'";
    const int status = std::system(command.c_str());
    return Result{WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(out), Slurp(err)};
  }
  fs::path Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

std::string Show(const Result& r) { return "exit " + std::to_string(r.code) + "\n--- stdout:\n" + r.out + "--- stderr:\n" + r.err; }

TEST_F(RecordCli, RecordsStreamsOfAPipelineAndReplaysThemToTheSameCsv) {
  Result r = Shell("percept record '" + kToneDemo + "' --stream tone.frames --stream thinned=thin.out -o rec.prec --out run --quiet");
  ASSERT_EQ(r.code, 0) << Show(r);
  ASSERT_TRUE(fs::exists(dir_ / "run/frames.csv")) << "the pipeline's own sinks still run";

  r = Shell("percept info rec.prec");
  ASSERT_EQ(r.code, 0) << Show(r);
  // 3 s of 1024-sample frames at 16 kHz: 46 whole frames, the last at 45 x 0.064 s; the throttle passes 12.
  EXPECT_THAT(r.out, HasSubstr("closed by its recorder (end of stream)"));
  EXPECT_THAT(r.out, HasSubstr("2 streams, 58 packets, 0 s to 2.88 s (2.88 s)"));
  EXPECT_THAT(r.out, ::testing::ContainsRegex("0  tone.frames +AudioFrame +1 +46 +0 +2.88"));
  EXPECT_THAT(r.out, ::testing::ContainsRegex("1  thinned +AudioFrame +1 +12 +0 +2.816"));

  Write("replay.yaml", R"(pipeline: replay
nodes:
  play: {type: player, params: {path: rec.prec, streams: [thinned]}}
  csv: {type: csv_sink, inputs: {in: play.out0}, params: {path: "${out}/frames.csv"}}
)");
  r = Shell("percept run replay.yaml --out replayed --quiet");
  ASSERT_EQ(r.code, 0) << Show(r);
  EXPECT_EQ(Slurp(dir_ / "replayed/frames.csv"), Slurp(dir_ / "run/frames.csv"));
}

TEST_F(RecordCli, BadStreamsAreReportedBeforeAnythingRuns) {
  Result r = Shell("percept record '" + kToneDemo + "' --stream thin.output --out run");
  EXPECT_EQ(r.code, 2) << Show(r);
  EXPECT_THAT(r.err, HasSubstr("--stream thin.output: error: input 'in0' of node 'recorder' (recorder) connects to 'thin.output'"));
  EXPECT_THAT(r.err, HasSubstr("did you mean 'out'?"));
  EXPECT_FALSE(fs::exists(dir_ / "run/recording.prec"));

  r = Shell("percept record '" + kToneDemo + "'");
  EXPECT_EQ(r.code, 2) << Show(r);
  EXPECT_THAT(r.err, HasSubstr("give the outputs to record"));
  r = Shell("percept record '" + kToneDemo + "' --stream thin");
  EXPECT_EQ(r.code, 2) << Show(r);
  r = Shell("percept record '" + kToneDemo + "' --stream a=tone.frames --stream a=thin.out");
  EXPECT_EQ(r.code, 2) << Show(r);
  EXPECT_THAT(r.err, HasSubstr("two streams are named 'a'"));
}

TEST_F(RecordCli, InfoRefusesFilesThatAreNotRecordings) {
  Result r = Shell("percept info '" + kToneDemo + "'");
  EXPECT_EQ(r.code, 2) << Show(r);
  EXPECT_THAT(r.err, HasSubstr("is not a Percept recording"));
}

// One byte flipped inside a packet: its checksum fails, the packets before it are still described,
// and the exit code says the file is damaged (a file cut short, below, exits 0).
TEST_F(RecordCli, InfoOnADamagedRecordingDescribesWhatPrecedesTheDamageAndExitsOne) {
  Result r = Shell("percept record '" + kToneDemo + "' --stream tone.frames -o rec.prec --out run --quiet");
  ASSERT_EQ(r.code, 0) << Show(r);
  std::string bytes;
  {
    std::ifstream in(dir_ / "rec.prec", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ASSERT_GT(bytes.size(), 100000u) << "46 frames of about 8 KB";
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x5a);
  Write("damaged.prec", bytes);
  r = Shell("percept info damaged.prec");
  EXPECT_EQ(r.code, 1) << Show(r);
  EXPECT_THAT(r.out, HasSubstr("damaged"));
  EXPECT_THAT(r.err, HasSubstr("error: "));
  EXPECT_THAT(r.out, ::testing::ContainsRegex("1 stream, (1[0-9]|2[0-9]|3[0-9]) packets")) << "about half of the 46 before the damage";
}

TEST_F(RecordCli, AKilledRecorderLeavesAFileThatReplaysUpToItsLastPacket) {
  // A slow pipeline to kill: a player pacing 3 s of tone frames in real time, recorded again.
  Result r = Shell("percept record '" + kToneDemo + "' --stream tone.frames -o source.prec --out run --quiet");
  ASSERT_EQ(r.code, 0) << Show(r);
  Write("slow.yaml", R"(pipeline: slow
nodes:
  play: {type: player, params: {path: source.prec, rate: 1}}
)");
  // exec: $! is then the recorder's own process, not a subshell around it. Killed once the file
  // holds a few packets (about 8 KB each), however long the start took on a slow machine.
  r = Shell(
      "(exec env -u PERCEPT_PLUGIN_PATH \"$PERCEPT\" record slow.yaml --stream play.out0 -o killed.prec --out slow --quiet) & "
      "pid=$!; for i in $(seq 400); do [ \"$(stat -c %s killed.prec 2>/dev/null || echo 0)\" -gt 40000 ] && break; sleep 0.05; done; "
      "kill -9 $pid; wait $pid");
  EXPECT_EQ(r.code, 128 + 9) << Show(r);

  percept::RecordingReader reader((dir_ / "killed.prec").string());
  percept::RecordedPacket p;
  int packets = 0;
  while (reader.next(p)) {
    p.decode();
    ++packets;
  }
  EXPECT_EQ(reader.end(), percept::RecordingEnd::kCutShort) << reader.problem();
  EXPECT_GT(packets, 3) << "killed after about five 64-ms frames were recorded";
  EXPECT_LT(packets, 46);

  r = Shell("percept info killed.prec");
  ASSERT_EQ(r.code, 0) << Show(r);
  EXPECT_THAT(r.out, HasSubstr("cut short: "));
  EXPECT_THAT(r.out, HasSubstr(std::to_string(packets) + " packets"));
}

}  // namespace
