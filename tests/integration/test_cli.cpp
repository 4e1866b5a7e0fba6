// The `percept` command line, run as a process from a fresh temporary folder: exit codes (0 ok,
// 1 failure while running, 2 invalid input), what each subcommand prints, and the files a run
// writes. Expected outputs are derived from the pipelines' text, not from earlier runs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
using ::testing::EndsWith;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

const std::string kToneDemo = std::string(PERCEPT_SOURCE_DIR) + "/pipelines/tone_demo.yaml";
const std::string kCsvHeader = "t,sample_rate,channels,frames,first_sample,rms_0,rms_1";

struct Result {
  int code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);) out.push_back(line);
  return out;
}

std::vector<std::string> Split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, sep);) out.push_back(cell);
  return out;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(PERCEPT_CLI)) << PERCEPT_CLI;
    dir_ = fs::temp_directory_path() /
           ("percept_cli_" + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);  // kept for a look when the test failed
  }

  // Runs `percept <args>` in the temporary folder, without any PERCEPT_PLUGIN_PATH unless `env`
  // gives one (e.g. "PERCEPT_PLUGIN_PATH=/x").
  Result Percept(const std::string& args, const std::string& env = "") {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string command = "cd '" + dir_.string() + "' && env -u PERCEPT_PLUGIN_PATH " + env + " '" + PERCEPT_CLI + "' " + args +
                                " >'" + out.string() + "' 2>'" + err.string() + "'";
    const int status = std::system(command.c_str());
    Result r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = Slurp(out);
    r.err = Slurp(err);
    return r;
  }

  fs::path Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  // `percept run` of `pipeline` with one variable set, which must stop before anything runs.
  Result RunThatStopsBeforeStarting(const fs::path& pipeline, const std::string& variable, const std::string& value);

  fs::path dir_;
};

std::string Show(const Result& r) { return "exit " + std::to_string(r.code) + "\n--- stdout:\n" + r.out + "--- stderr:\n" + r.err; }

Result Cli::RunThatStopsBeforeStarting(const fs::path& pipeline, const std::string& variable, const std::string& value) {
  Result r =
      Percept("run '" + pipeline.string() + "' --quiet --set " + variable + "='" + value + "' --out '" + (dir_ / "out").string() + "'");
  EXPECT_EQ(r.code, 2) << Show(r);
  EXPECT_THAT(r.err, HasSubstr("nothing was run")) << Show(r);
  return r;
}

// The tone demo writes the frames the throttle lets through. Frames are 1024 samples at 16 kHz,
// i.e. 64 ms: frame k starts at t = 0.064 k s (sample 1024 k). `duration` s give
// floor(16000 duration / 1024) whole frames (the tail shorter than a frame is not emitted). The throttle passes frame 0, then the first
// frame at least `period` after the last one passed: every n-th frame with n = ceil(period / 0.064).
std::vector<int> PassedFrames(double duration, double period) {
  const int frames = static_cast<int>(std::floor(16000 * duration / 1024));
  const int every = static_cast<int>(std::ceil(period / 0.064 - 1e-9));
  std::vector<int> out;
  for (int k = 0; k < frames; k += every) out.push_back(k);
  return out;
}

// Checks frames.csv of a `duration` s tone demo run: the header, then one row per passed frame at
// its time and first sample, 2 channels at 16 kHz, 1024 samples, and the RMS of a 0.5 sine over
// whole periods, 0.5/sqrt(2): 500 Hz has 32 periods in 1024 samples.
void ExpectToneCsv(const fs::path& csv, const std::vector<int>& frames) {
  const std::string text = Slurp(csv);
  const auto lines = Lines(text);
  ASSERT_EQ(lines.size(), frames.size() + 1) << text;
  EXPECT_EQ(lines[0], kCsvHeader);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    SCOPED_TRACE("row " + std::to_string(i + 1) + ": " + lines[i + 1]);
    const auto cells = Split(lines[i + 1], ',');
    ASSERT_EQ(cells.size(), 7u);
    EXPECT_NEAR(std::stod(cells[0]), 0.064 * frames[i], 1e-12);
    EXPECT_EQ(cells[1], "16000");
    EXPECT_EQ(cells[2], "2");
    EXPECT_EQ(cells[3], "1024");
    EXPECT_EQ(cells[4], std::to_string(1024 * frames[i]));
    EXPECT_NEAR(std::stod(cells[5]), 0.5 / std::sqrt(2.0), 1e-6);
    EXPECT_NEAR(std::stod(cells[6]), 0.5 / std::sqrt(2.0), 1e-6);
  }
  EXPECT_EQ(text.back(), '\n');
}

TEST_F(Cli, RunToneDemoWritesThrottledFramesAndSummary) {
  // 3 s: 47 frames (46 full, one of 896 samples); period 0.25 s: every 4th (4 x 64 = 256 ms >= 250,
  // 3 x 64 = 192 < 250), frames 0, 4, ..., 44: 12 rows plus the header, 13 lines.
  const std::vector<int> frames = PassedFrames(3.0, 0.25);
  ASSERT_EQ(frames.size(), 12u);
  ASSERT_EQ(frames.back(), 44);

  Result r = Percept("run '" + kToneDemo + "' --out '" + (dir_ / "out").string() + "'");
  ASSERT_EQ(r.code, 0) << Show(r);
  ExpectToneCsv(dir_ / "out/frames.csv", frames);
  EXPECT_EQ(Lines(Slurp(dir_ / "out/frames.csv")).size(), 13u);

  const auto json = Lines(Slurp(dir_ / "out/frames.jsonl"));
  ASSERT_EQ(json.size(), 12u);
  EXPECT_THAT(json[0],
              StartsWith(R"({"t":0,"type":"AudioFrame","sample_rate":16000,"channels":2,"frames":1024,"first_sample":0,"rms_0":)"));
  EXPECT_THAT(json[1], StartsWith(R"({"t":0.256,"type":"AudioFrame",)"));
  EXPECT_THAT(json[1], HasSubstr(R"("first_sample":4096,)"));
  EXPECT_THAT(json[11], StartsWith(R"({"t":2.816,)"));

  const std::string summary = Slurp(dir_ / "out/summary.json");
  EXPECT_THAT(summary, HasSubstr(R"("pipeline": "tone_demo")"));
  EXPECT_THAT(summary, HasSubstr(R"("variant": "base")"));
  EXPECT_THAT(summary, HasSubstr(R"("interrupted": false)"));
  EXPECT_THAT(summary, HasSubstr(R"({"name": "tone", "type": "synthetic_source", "packets_in": 0, "packets_out": 46,)"));
  EXPECT_THAT(summary, HasSubstr(R"({"name": "thin", "type": "throttle", "packets_in": 46, "packets_out": 12,)"));
  EXPECT_THAT(summary, HasSubstr(R"({"name": "csv", "type": "csv_sink", "packets_in": 12, "packets_out": 0,)"));
  EXPECT_THAT(summary, HasSubstr(R"({"node": "csv", "param": "path", "path": "frames.csv"})"));  // relative to the folder
  // The per-node table on stdout.
  EXPECT_THAT(r.out, HasSubstr("thin"));
  EXPECT_THAT(r.out, HasSubstr("tone_demo in "));
}

TEST_F(Cli, RunOutputsAreIdenticalForAnyNumberOfThreads) {
  Result one = Percept("run '" + kToneDemo + "' --quiet --threads 1 --out '" + (dir_ / "t1").string() + "'");
  ASSERT_EQ(one.code, 0) << Show(one);
  Result eight = Percept("run '" + kToneDemo + "' --quiet --threads 8 --out '" + (dir_ / "t8").string() + "'");
  ASSERT_EQ(eight.code, 0) << Show(eight);
  for (const char* file : {"frames.csv", "frames.jsonl"}) {
    SCOPED_TRACE(file);
    const std::string a = Slurp(dir_ / "t1" / file), b = Slurp(dir_ / "t8" / file);
    EXPECT_EQ(Lines(a).size(), file == std::string("frames.csv") ? 13u : 12u) << a;
    EXPECT_TRUE(a == b) << "--threads 1:\n" << a << "--threads 8:\n" << b;
  }
  EXPECT_EQ(one.out, "") << "--quiet printed a table";
}

TEST_F(Cli, RunSetChangesVariablesAndParameters) {
  // period 0.5 s: every 8th frame (512 ms >= 500, 448 < 500), frames 0, 8, ..., 40.
  Result r = Percept("run '" + kToneDemo + "' --quiet --set period=0.5 --out '" + (dir_ / "var").string() + "'");
  ASSERT_EQ(r.code, 0) << Show(r);
  ExpectToneCsv(dir_ / "var/frames.csv", {0, 8, 16, 24, 32, 40});
  // thin.period=1 s: every 16th frame (1024 ms >= 1000, 960 < 1000), frames 0, 16, 32.
  r = Percept("run '" + kToneDemo + "' --quiet --set thin.period=1 --out '" + (dir_ / "param").string() + "'");
  ASSERT_EQ(r.code, 0) << Show(r);
  ExpectToneCsv(dir_ / "param/frames.csv", {0, 16, 32});
}

TEST_F(Cli, AnOutputOutsideTheOutputFolderIsNamedWhereTheRunSaysWhereItsOutputsAre) {
  // A bare file name is relative to the working directory, not to --out.
  Result r = Percept("run '" + kToneDemo + "' --set csv.path=frames.csv --out '" + (dir_ / "out").string() + "'");
  ASSERT_EQ(r.code, 0) << Show(r);
  EXPECT_TRUE(fs::exists(dir_ / "frames.csv"));
  EXPECT_THAT(r.out, HasSubstr("; outputs in " + (dir_ / "out").string() + " and frames.csv\n")) << Show(r);
  EXPECT_THAT(Slurp(dir_ / "out/summary.json"), HasSubstr(R"("path": ")" + (dir_ / "frames.csv").string() + "\"")) << "outside: absolute";
  // Within the folder (given with a trailing slash) nothing is named beside it.
  r = Percept("run '" + kToneDemo + "' --out '" + (dir_ / "out").string() + "/'");
  ASSERT_EQ(r.code, 0) << Show(r);
  EXPECT_THAT(r.out, HasSubstr("; outputs in " + (dir_ / "out").string() + "/\n")) << Show(r);
  // Nor within a folder reached through a symbolic link, the files named by the real path.
  fs::create_symlink(dir_ / "out", dir_ / "link");
  r = Percept("run '" + kToneDemo + "' --set csv.path='" + (dir_ / "out/frames.csv").string() + "' --out '" + (dir_ / "link").string() +
              "'");
  ASSERT_EQ(r.code, 0) << Show(r);
  EXPECT_THAT(r.out, HasSubstr("; outputs in " + (dir_ / "link").string() + "\n")) << Show(r);
}

TEST_F(Cli, RunSeedOffsetIsAddedToEverySeed) {
  // The noise variant's source has seed 1 (its default): --seed-offset 4 must draw what seed 5 draws.
  auto run = [&](const std::string& extra, const std::string& out) {
    const Result r = Percept("run '" + kToneDemo + "' --quiet --variant noise " + extra + " --out '" + (dir_ / out).string() + "'");
    EXPECT_EQ(r.code, 0) << Show(r);
    return Slurp(dir_ / out / "frames.csv");
  };
  const std::string plain = run("", "plain"), offset = run("--seed-offset 4", "offset"), seed5 = run("--set tone.seed=5", "seed5");
  EXPECT_EQ(Lines(plain).size(), 13u);
  EXPECT_TRUE(offset == seed5) << "--seed-offset 4:\n" << offset << "seed 5:\n" << seed5;
  EXPECT_FALSE(offset == plain);
  EXPECT_THAT(Slurp(dir_ / "offset/summary.json"), HasSubstr(R"("seed_offset": 4,)"));
  const Result negative = Percept("run '" + kToneDemo + "' --seed-offset -1");
  EXPECT_EQ(negative.code, 2) << Show(negative);
}

TEST_F(Cli, RunVariantEveryFrameWritesAllFrames) {
  // No throttle: all 46 whole frames; the 48000 - 46 x 1024 = 896 samples left are not a frame.
  Result r = Percept("run '" + kToneDemo + "' --quiet --variant every_frame --out '" + (dir_ / "out").string() + "'");
  ASSERT_EQ(r.code, 0) << Show(r);
  std::vector<int> all(46);
  for (int k = 0; k < 46; ++k) all[static_cast<std::size_t>(k)] = k;
  ExpectToneCsv(dir_ / "out/frames.csv", all);
  const auto lines = Lines(Slurp(dir_ / "out/frames.csv"));
  ASSERT_EQ(lines.size(), 47u);
  EXPECT_THAT(lines[46], StartsWith("2.88,16000,2,1024,46080,"));
  EXPECT_EQ(Lines(Slurp(dir_ / "out/frames.jsonl")).size(), 46u);
  EXPECT_THAT(Slurp(dir_ / "out/summary.json"), HasSubstr(R"("variant": "every_frame")"));
}

TEST_F(Cli, ValidateBrokenPipelineExitsTwoWithFileLineColumn) {
  // Line 9: `    params: {perod: 0.5}`; the key starts at column 14.
  const fs::path p = Write("broken.yaml", R"yaml(pipeline: broken
nodes:
  tone:
    type: synthetic_source
    params: {duration: 0.5}
  thin:
    type: throttle
    inputs: {in: tone.frames}
    params: {perod: 0.5}
)yaml");
  Result r = Percept("validate '" + p.string() + "'");
  EXPECT_EQ(r.code, 2) << Show(r);
  EXPECT_THAT(r.err, HasSubstr(p.string() + ":9:14: error: unknown parameter 'perod' of node 'thin' (throttle); did you mean 'period'?"))
      << Show(r);
  EXPECT_THAT(r.err, HasSubstr("1 error; nothing was run.")) << Show(r);
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "validate created the output folder";

  Result ok = Percept("validate '" + kToneDemo + "'");
  EXPECT_EQ(ok.code, 0) << Show(ok);
  EXPECT_THAT(ok.out, HasSubstr("valid (5 nodes; 3 variants checked)"));
}

TEST_F(Cli, AMisspelledCommandIsNamedWithTheNearestOne) {
  Result r = Percept("runn pipelines/tone_demo.yaml");
  EXPECT_EQ(r.code, 2) << Show(r);
  EXPECT_THAT(r.err, HasSubstr("error: unknown command 'runn'; did you mean 'run'?")) << Show(r);
}

TEST_F(Cli, AnInputFileThatDoesNotExistStopsRunBeforeAnythingRunsAndIsAWarningInValidate) {
  // Line 5: `    params: {path: "${input}/audio.wav"}`; the quoted value starts at column 20.
  const fs::path p = Write("reads.yaml", R"yaml(pipeline: reads
nodes:
  mic:
    type: wav_source
    params: {path: "${input}/audio.wav"}
  csv:
    type: csv_sink
    inputs: {in: mic.frames}
    params: {path: "${out}/frames.csv"}
)yaml");
  const std::string missing = (dir_ / "no_recording").string();
  Result r = RunThatStopsBeforeStarting(p, "input", missing);
  EXPECT_THAT(r.err, HasSubstr(p.string() + ":5:20: error: parameter 'path' of node 'mic' (wav_source): '" + missing +
                               "/audio.wav' does not exist"))
      << Show(r);
  EXPECT_FALSE(fs::exists(dir_ / "out/frames.csv")) << "a sink opened before the check";
  Result v = Percept("validate '" + p.string() + "' --set input='" + missing + "'");
  EXPECT_EQ(v.code, 0) << Show(v);
  EXPECT_THAT(v.err, HasSubstr(":5:20: warning: parameter 'path' of node 'mic' (wav_source)")) << Show(v);
}

// A video source is a file, a camera index or a GStreamer pipeline: only a file is checked before
// the run.
TEST_F(Cli, AMissingVideoFileStopsRunBeforeAnythingRunsButACameraIndexIsNotAFile) {
  // Line 5: `    params: {source: "${source}", max_frames: 1}`; the quoted value starts at column 22.
  const fs::path p = Write("video.yaml", R"yaml(pipeline: video
nodes:
  camera:
    type: video_source
    params: {source: "${source}", max_frames: 1}
)yaml");
  const std::string missing = (dir_ / "no_recording" / "video.avi").string();
  Result r = RunThatStopsBeforeStarting(p, "source", missing);
  EXPECT_THAT(r.err,
              HasSubstr(p.string() + ":5:22: error: parameter 'source' of node 'camera' (video_source): '" + missing + "' does not exist"))
      << Show(r);
  for (const std::string not_a_file : {"57", "videotestsrc num-buffers=1 ! appsink"}) {
    Result v = Percept("validate '" + p.string() + "' --set source='" + not_a_file + "'");
    EXPECT_EQ(v.code, 0) << Show(v);
    EXPECT_THAT(v.err, Not(HasSubstr("does not exist"))) << Show(v);
  }
  Result listing = Percept("inspect video_source");
  EXPECT_THAT(listing.out, HasSubstr("input source")) << Show(listing);
}

TEST_F(Cli, AFolderGivenAsThePipelineIsAnErrorNamingIt) {
  Result r = Percept("validate '" + dir_.string() + "'");
  EXPECT_EQ(r.code, 2) << Show(r);
  EXPECT_THAT(r.err, HasSubstr(dir_.string() + ": error: this is a folder, not a pipeline file")) << Show(r);
}

TEST_F(Cli, ValidateChecksEveryVariantWhenNoneIsChosen) {
  // Line 9: the variant's patch misspells the parameter, column 25 (`signall`).
  const fs::path p = Write("bad_variant.yaml", R"yaml(pipeline: bad_variant
nodes:
  tone:
    type: synthetic_source
    params: {duration: 0.5}
variants:
  noise:
    nodes:
      tone: {params: {signall: noise}}
)yaml");
  Result r = Percept("validate '" + p.string() + "'");
  EXPECT_EQ(r.code, 2) << Show(r);
  EXPECT_THAT(r.err, HasSubstr("variant 'noise':")) << Show(r);
  EXPECT_THAT(r.err,
              HasSubstr(p.string() + ":9:23: error: unknown parameter 'signall' of node 'tone' (synthetic_source); did you mean 'signal'?"))
      << Show(r);
  EXPECT_THAT(r.err, HasSubstr("1 of 1 variants are invalid")) << Show(r);
}

TEST_F(Cli, RunThatFailsExitsOneNamesTheNodeAndKeepsCompleteRows) {
  // gate fails on its 4th packet; the sink has written the 3 packets gate passed before failing:
  // complete rows, then nothing.
  const fs::path p = Write("failing.yaml", R"yaml(pipeline: failing
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2, 0.3, 0.4, 0.5]}
  gate:
    type: fail_at
    inputs: {in: src.out}
    params: {fail_at: 4}
  csv:
    type: csv_sink
    inputs: {in: gate.out}
    params: {path: "${out}/numbers.csv"}
)yaml");
  Result r = Percept("run '" + p.string() + "' --threads 1 --out '" + (dir_ / "out").string() + "'",
                     std::string("PERCEPT_PLUGIN_PATH='") + PERCEPT_TEST_PLUGIN_DIR + "'");
  EXPECT_EQ(r.code, 1) << Show(r);
  EXPECT_THAT(r.err, HasSubstr("node 'gate' (fail_at) failed in process(): packet 4 is poisoned")) << Show(r);
  EXPECT_EQ(Slurp(dir_ / "out/numbers.csv"), "t,value\n0.1,1\n0.2,2\n0.3,3\n");
  // The summary says why, and has no "interrupted" key, so `compare --resume` does not take it for a finished run.
  const std::string summary = Slurp(dir_ / "out/summary.json");
  EXPECT_THAT(summary, HasSubstr(R"("failed": true)"));
  EXPECT_THAT(summary, HasSubstr(R"(failed in process(): packet 4 is poisoned)"));
  EXPECT_THAT(summary, Not(HasSubstr("interrupted")));
  EXPECT_THAT(summary, EndsWith("\"\n}\n"));

  // After the failure the graph drains what was read before it, so any thread count writes the same rows.
  r = Percept("run '" + p.string() + "' --threads 4 --out '" + (dir_ / "out4").string() + "'",
              std::string("PERCEPT_PLUGIN_PATH='") + PERCEPT_TEST_PLUGIN_DIR + "'");
  EXPECT_EQ(r.code, 1) << Show(r);
  EXPECT_EQ(Slurp(dir_ / "out4/numbers.csv"), "t,value\n0.1,1\n0.2,2\n0.3,3\n");
}

TEST_F(Cli, AfterAFailureEveryBranchDrainsUpToItsTime) {
  // gate fails on the packet at 0.4 s. The other branch still processes all its packets up to 0.4 s,
  // with any thread count (before, it stopped wherever it was when the failure happened).
  const fs::path p = Write("failing_two.yaml", R"yaml(pipeline: failing_two
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]}
  gate:
    type: fail_at
    inputs: {in: src.out}
    params: {fail_at: 4}
  other:
    type: number_source
    params: {times: [0.15, 0.25, 0.35, 0.45, 0.55, 0.65, 0.75]}
  csv:
    type: csv_sink
    inputs: {in: other.out}
    params: {path: "${out}/other.csv"}
)yaml");
  for (const int threads : {1, 4}) {
    const fs::path out = dir_ / ("out" + std::to_string(threads));
    Result r = Percept("run '" + p.string() + "' --threads " + std::to_string(threads) + " --quiet --out '" + out.string() + "'",
                       std::string("PERCEPT_PLUGIN_PATH='") + PERCEPT_TEST_PLUGIN_DIR + "'");
    EXPECT_EQ(r.code, 1) << Show(r);
    // Every row up to 0.4 s; a branch that had run ahead before the failure was known may have
    // written later ones, each complete.
    const std::string rows = Slurp(out / "other.csv"), up_to_failure = "t,value\n0.15,1\n0.25,2\n0.35,3\n";
    const std::string all = up_to_failure + "0.45,4\n0.55,5\n0.65,6\n0.75,7\n";
    EXPECT_TRUE(rows.starts_with(up_to_failure) && all.starts_with(rows) && rows.back() == '\n') << threads << " threads:\n" << rows;
  }
}

TEST_F(Cli, ANodeThatFailsInOpenIsNamedAndNothingRuns) {
  const fs::path p = Write("broken_device.yaml", R"yaml(pipeline: broken_device
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  csv:
    type: csv_sink
    inputs: {in: src.out}
    params: {path: "${out}/numbers.csv"}
  device:
    type: fail_at
    inputs: {in: src.out}
    params: {in_open: true}
  device_csv:
    type: csv_sink
    inputs: {in: device.out}
    params: {path: "${out}/device.csv"}
)yaml");
  const Result r = Percept("run '" + p.string() + "' --quiet --out '" + (dir_ / "out").string() + "'",
                           std::string("PERCEPT_PLUGIN_PATH='") + PERCEPT_TEST_PLUGIN_DIR + "'");
  EXPECT_EQ(r.code, 2) << "a configuration the node refuses is invalid input\n" << Show(r);
  EXPECT_THAT(r.err, HasSubstr("broken_device.yaml:10:3: node 'device' (fail_at) failed in open(): the device is not there")) << Show(r);
  EXPECT_THAT(r.err, HasSubstr("Nothing was run")) << Show(r);
  // No packet ran, so no sink holds a row (csv_sink writes its header with its first row).
  for (const char* name : {"numbers.csv", "device.csv"}) {
    if (fs::exists(dir_ / "out" / name)) {
      EXPECT_EQ(Slurp(dir_ / "out" / name), "") << name;
    }
  }
  EXPECT_THAT(Slurp(dir_ / "out/summary.json"), HasSubstr(R"("failed": true)"));
}

// A run on files paced at real time, as a child process the test can signal, so that a signal lands
// while it is running: numbers once every 0.1 s for a minute, into numbers.csv, through `middle`.
class CliSignals : public Cli {
 protected:
  pid_t Start(const std::string& middle) {
    std::string times;
    for (int k = 1; k <= 600; ++k) times += (k > 1 ? ", " : "") + std::to_string(0.1 * k);
    const fs::path p =
        Write("minute.yaml", "pipeline: minute\nnodes:\n  src:\n    type: number_source\n    params: {times: [" + times + "]}\n" + middle +
                                 "  csv:\n    type: csv_sink\n    inputs: {in: last.out}\n"
                                 "    params: {path: \"${out}/numbers.csv\"}\n");
    const std::vector<std::string> args{PERCEPT_CLI, "run", p.string(), "--rate", "1", "--out", (dir_ / "out").string()};
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const std::string log = (dir_ / "run.log").string();
    const pid_t child = ::fork();
    if (child == 0) {
      ::setenv("PERCEPT_PLUGIN_PATH", PERCEPT_TEST_PLUGIN_DIR, 1);
      std::freopen(log.c_str(), "w", stdout);
      std::freopen(log.c_str(), "a", stderr);
      ::execv(PERCEPT_CLI, argv.data());
      std::_Exit(127);
    }
    // numbers.csv is stored at least once a second while the run goes on: wait for a few rows.
    for (int waited = 0; waited < 600 && Lines(Slurp(dir_ / "out/numbers.csv")).size() < 4; ++waited)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    return child;
  }
  // The child's exit code, or -1 (after killing it) when it has not ended within `seconds`.
  static int Wait(pid_t child, double seconds) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    int status = 0;
    while (::waitpid(child, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > deadline) {
        ::kill(child, SIGKILL);
        ::waitpid(child, &status, 0);
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  // Every row of numbers.csv is whole and they count 1, 2, 3, ... without a gap: nothing was lost.
  void ExpectCompleteRows(std::size_t fewer_than) {
    const std::string text = Slurp(dir_ / "out/numbers.csv");
    const auto lines = Lines(text);
    ASSERT_GE(lines.size(), 4u) << text;
    EXPECT_EQ(lines[0], "t,value");
    EXPECT_EQ(text.back(), '\n');
    for (std::size_t i = 1; i < lines.size(); ++i) ASSERT_EQ(Split(lines[i], ',').at(1), std::to_string(i)) << lines[i];
    EXPECT_LT(lines.size(), fewer_than) << "the run was not cut short";
  }
};

TEST_F(CliSignals, SigtermStopsARunOnFilesWithCompleteOutputsAndExitCode130) {
  const pid_t child = Start("  last:\n    type: tee\n    inputs: {in: src.out}\n");
  ::kill(child, SIGTERM);
  EXPECT_EQ(Wait(child, 30), 130) << Slurp(dir_ / "run.log");
  EXPECT_THAT(Slurp(dir_ / "run.log"), HasSubstr("(interrupted)"));
  ExpectCompleteRows(601);
  EXPECT_THAT(Slurp(dir_ / "out/summary.json"), HasSubstr(R"("interrupted": true)"));
}

TEST_F(CliSignals, ASecondSignalMoreThanASecondLaterAbortsAtOnce) {
  // `last` takes a minute to close, so the first signal's orderly stop would take that long.
  const pid_t child = Start("  last:\n    type: slow_close\n    inputs: {in: src.out}\n    params: {close_seconds: 60}\n");
  ::kill(child, SIGINT);
  std::this_thread::sleep_for(std::chrono::seconds(3));  // well past the second that a repeat is ignored for
  ::kill(child, SIGINT);
  EXPECT_EQ(Wait(child, 20), 130) << "the second signal did not end the run\n" << Slurp(dir_ / "run.log");
  EXPECT_THAT(Slurp(dir_ / "run.log"), HasSubstr("a second Ctrl-C aborts at once"));
  // What was stored before the abort is whole rows.
  ExpectCompleteRows(601);
}

TEST_F(Cli, PluginPathInPipelineFileLoadsTestPlugins) {
  // The same failing pipeline finds fail_at through its own `plugin_path:` entry.
  const fs::path p = Write("failing.yaml", std::string("pipeline: failing\nplugin_path: ") + PERCEPT_TEST_PLUGIN_DIR + R"yaml(
nodes:
  src:
    type: number_source
    params: {times: [0.1, 0.2]}
  gate:
    type: fail_at
    inputs: {in: src.out}
    params: {fail_at: 2}
)yaml");
  Result r = Percept("run '" + p.string() + "' --quiet --out '" + (dir_ / "out").string() + "'");
  EXPECT_EQ(r.code, 1) << Show(r);
  EXPECT_THAT(r.err, HasSubstr("node 'gate' (fail_at) failed in process(): packet 2 is poisoned")) << Show(r);
}

TEST_F(Cli, PluginsListsThrottleWithItsLibrary) {
  Result r = Percept("plugins");
  ASSERT_EQ(r.code, 0) << Show(r);
  bool found = false;
  for (const auto& line : Lines(r.out)) {
    std::stringstream ss(line);
    std::string type, library;
    ss >> type >> library;
    if (type == "throttle") {
      found = true;
      EXPECT_EQ(library, "percept_io") << line;
      EXPECT_THAT(line, HasSubstr("passes at most one packet per period"));
    }
    EXPECT_NE(library, "percept_testnodes") << "test plugins are listed without PERCEPT_PLUGIN_PATH: " << line;
  }
  EXPECT_TRUE(found) << Show(r);
}

TEST_F(Cli, InspectShowsParameterDefaultRangeAndUnit) {
  Result r = Percept("inspect throttle");
  ASSERT_EQ(r.code, 0) << Show(r);
  EXPECT_THAT(r.out, StartsWith("throttle\n  passes at most one packet per period\n"));
  EXPECT_THAT(r.out, HasSubstr("Library: percept_io 0.1.0"));
  EXPECT_THAT(r.out, HasSubstr("  in               Any"));
  const auto lines = Lines(r.out);
  auto at = std::find_if(lines.begin(), lines.end(), [](const std::string& l) { return l.rfind("  period ", 0) == 0; });
  ASSERT_NE(at, lines.end()) << Show(r);
  ASSERT_GE(lines.end() - at, 4) << Show(r);
  EXPECT_THAT(at[0], HasSubstr("double"));
  EXPECT_THAT(at[0], HasSubstr("default 1"));
  EXPECT_THAT(at[1], HasSubstr("range (0, "));  // > 0, no upper bound
  EXPECT_THAT(at[2], HasSubstr("unit s"));
  EXPECT_THAT(at[3], HasSubstr("minimum time between packets let through"));
}

TEST_F(Cli, InspectUnknownTypeExitsTwoWithSuggestion) {
  Result r = Percept("inspect nosuch");
  EXPECT_EQ(r.code, 2) << Show(r);
  EXPECT_THAT(r.err, HasSubstr("error: unknown node type 'nosuch'"));
  EXPECT_THAT(r.err, HasSubstr("fix: `percept plugins` lists the node types found; searched: "));
  EXPECT_THAT(r.err, HasSubstr("add its folder to PERCEPT_PLUGIN_PATH or to the pipeline's plugin_path:"));
  r = Percept("inspect throtle");
  EXPECT_EQ(r.code, 2) << Show(r);
  EXPECT_THAT(r.err, HasSubstr("unknown node type 'throtle'; did you mean 'throttle'?"));
  // A mistyped plugin folder is named as one that does not exist.
  r = Percept("inspect level_flag", "PERCEPT_PLUGIN_PATH=/nonexistent/plugin");
  EXPECT_EQ(r.code, 2) << Show(r);
  EXPECT_THAT(r.err, HasSubstr("/nonexistent/plugin (does not exist)"));
}

TEST_F(Cli, GraphPrintsDotWithEveryEdge) {
  Result r = Percept("graph '" + kToneDemo + "'");
  ASSERT_EQ(r.code, 0) << Show(r);
  EXPECT_THAT(r.out, StartsWith("digraph \"tone_demo\" {\n"));
  EXPECT_THAT(r.out, ::testing::EndsWith("}\n"));
  EXPECT_THAT(r.out, HasSubstr(R"dot("thin" [label="thin\n(throttle)"];)dot"));
  // The four connections of tone_demo.yaml, with ports and the (resolved) type carried.
  EXPECT_THAT(r.out, HasSubstr(R"("tone" -> "thin" [label="frames → in\nAudioFrame"];)"));
  EXPECT_THAT(r.out, HasSubstr(R"("thin" -> "frames" [label="out → in\nAudioFrame"];)"));
  EXPECT_THAT(r.out, HasSubstr(R"("frames" -> "csv" [label="out → in\nAudioFrame"];)"));
  EXPECT_THAT(r.out, HasSubstr(R"("frames" -> "jsonl" [label="out → in\nAudioFrame"];)"));
  std::size_t edges = 0;
  for (const auto& line : Lines(r.out)) edges += line.find(" -> ") != std::string::npos;
  EXPECT_EQ(edges, 4u) << r.out;

  // A variant rewires the graph: the tee reads the source, the throttle is gone.
  r = Percept("graph '" + kToneDemo + "' --variant every_frame");
  ASSERT_EQ(r.code, 0) << Show(r);
  EXPECT_THAT(r.out, HasSubstr(R"("tone" -> "frames" [label="frames → in\nAudioFrame"];)"));
  EXPECT_THAT(r.out, Not(HasSubstr("\"thin\"")));
}

// Every shipped pipeline, and each of its variants on its own, builds (its recordings need not exist).
TEST_F(Cli, EveryShippedPipelineAndVariantIsValid) {
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(PERCEPT_SOURCE_DIR) / "pipelines")) {
    if (entry.path().extension() != ".yaml") continue;
    Result r = Percept("validate '" + entry.path().string() + "'");
    EXPECT_EQ(r.code, 0) << Show(r);
    EXPECT_THAT(r.out, HasSubstr(": valid (")) << Show(r);
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

TEST_F(Cli, VariantsListsBaseAndEveryVariant) {
  Result r = Percept("variants '" + kToneDemo + "'");
  ASSERT_EQ(r.code, 0) << Show(r);
  const auto lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 4u) << r.out;
  EXPECT_THAT(lines[0], StartsWith("base "));
  EXPECT_THAT(lines[0], HasSubstr("the pipeline as written"));
  EXPECT_THAT(lines[1], StartsWith("noise "));
  EXPECT_THAT(lines[1], HasSubstr("white noise instead of the tone (patches: tone)"));
  EXPECT_THAT(lines[2], StartsWith("every_frame "));
  EXPECT_THAT(lines[2], HasSubstr("no thinning; the tee reads the source directly (patches: frames, thin)"));
  EXPECT_THAT(lines[3], StartsWith("no_json "));
  EXPECT_THAT(lines[3], HasSubstr("CSV only (patches: jsonl)"));
}

TEST_F(Cli, UnknownVariantExitsTwo) {
  Result r = Percept("validate '" + kToneDemo + "' --variant nosie");
  EXPECT_EQ(r.code, 2) << Show(r);
  EXPECT_THAT(r.err, HasSubstr("unknown variant 'nosie'; did you mean 'noise'?"));
  EXPECT_THAT(r.err, HasSubstr("variants of this pipeline: base, noise, every_frame, no_json"));
}

TEST_F(Cli, UnknownFlagExitsTwo) {
  Result r = Percept("run '" + kToneDemo + "' --bogus");
  EXPECT_EQ(r.code, 2) << Show(r);
  EXPECT_THAT(r.err, HasSubstr("error: unknown option '--bogus' for `percept run`\n"));
  EXPECT_THAT(r.err, HasSubstr("fix: `percept run --help` lists its options"));
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "bad usage ran the pipeline";
  r = Percept("frobnicate");
  EXPECT_EQ(r.code, 2) << Show(r);
  // A misspelled option is named with the nearest, its value (which CLI11 lists first) left alone.
  r = Percept("run '" + kToneDemo + "' --varaint noise --thread=2");
  EXPECT_EQ(r.code, 2) << Show(r);
  EXPECT_THAT(r.err, HasSubstr("unknown option '--varaint' for `percept run`; did you mean '--variant'?"));
  EXPECT_THAT(r.err, HasSubstr("unknown option '--thread' for `percept run`; did you mean '--threads'?"));
  EXPECT_THAT(r.err, Not(HasSubstr("'noise'")));
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "bad usage ran the pipeline";
  // CLI11 names the required option missing first; the misspelling behind it is named too.
  r = Percept("compare '" + kToneDemo + "' --varaints base --dataset d");
  EXPECT_EQ(r.code, 2) << Show(r);
  EXPECT_THAT(r.err, HasSubstr("unknown option '--varaints' for `percept compare`; did you mean '--variants'?"));
}

TEST_F(Cli, CompareAndTrainRefuseASetOfTheRecordingTheyChooseThemselves) {
  // compare and train set `input` (and `out`) for every recording: a user's value would win, and
  // every run would read one recording, scored against the others' truth.
  for (const std::string& command : {"compare '" + kToneDemo + "' --variants base", "train '" + kToneDemo + "'"}) {
    Result r = Percept(command + " --dataset '" + dir_.string() + "' --set input=elsewhere");
    EXPECT_EQ(r.code, 2) << Show(r);
    EXPECT_THAT(r.err, HasSubstr("--set input=elsewhere cannot be given to `percept"));
    EXPECT_THAT(r.err, HasSubstr("it sets `input` itself for each recording of the data set"));
  }
}

TEST_F(Cli, FilesLeftFromAnEarlierRunAreNamedUnlessANodeWritesThemBesideItsOwn) {
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  // frames.csv's companions in another format (a node's stills, heat maps) are this run's; the same
  // format under a longer name is another node's output, from an earlier run.
  for (const char* name : {"frames_0001.png", "frames_visual.csv", "frames.json"}) std::ofstream(out / name) << "x\n";
  Result r = Percept("run '" + kToneDemo + "' --quiet --out '" + out.string() + "'");
  ASSERT_EQ(r.code, 0) << Show(r);
  EXPECT_THAT(r.err, HasSubstr("holds files this run does not write, left from an earlier one: frames.json, frames_visual.csv;"));
}

TEST_F(Cli, BaseJoinedWithAnotherVariantIsNamedAsSuch) {
  for (const std::string variant : {"base+noise", "noise+base"}) {
    Result r = Percept("run '" + kToneDemo + "' --variant " + variant + " --out '" + (dir_ / "out").string() + "'");
    EXPECT_EQ(r.code, 2) << Show(r);
    EXPECT_THAT(r.err, HasSubstr("joins base with other variants, but base is the pipeline without any"));
    EXPECT_THAT(r.err, Not(HasSubstr("unknown variant")));
  }
  // `base+` is only a dangling '+'.
  Result r = Percept("run '" + kToneDemo + "' --variant base+ --out '" + (dir_ / "out").string() + "'");
  EXPECT_EQ(r.code, 2) << Show(r);
  EXPECT_THAT(r.err, HasSubstr("'base+' ends with '+'"));
  EXPECT_THAT(r.err, HasSubstr("1 error;"));
  // compare builds every variant with the same loader.
  fs::create_directories(dir_ / "d" / "test" / "r1");
  std::ofstream(dir_ / "d" / "test" / "r1" / "truth.csv") << "t\n";
  r = Percept("compare '" + kToneDemo + "' --variants base+noise --dataset '" + (dir_ / "d").string() + "' --out '" +
              (dir_ / "cmp").string() + "'");
  EXPECT_EQ(r.code, 2) << Show(r);
  EXPECT_THAT(r.err, HasSubstr("joins base with other variants, but base is the pipeline without any"));
}

TEST_F(Cli, SetBeforeThePipelineTakesOneValue) {
  Result r = Percept("run --set period=0.5 '" + kToneDemo + "' --quiet --set duration=1.0 --out '" + (dir_ / "out").string() + "'");
  ASSERT_EQ(r.code, 0) << Show(r);
  ExpectToneCsv(dir_ / "out/frames.csv", PassedFrames(1.0, 0.5));
}

TEST_F(Cli, SetWithoutEqualsExitsTwo) {
  Result r = Percept("run '" + kToneDemo + "' --set duration --out '" + (dir_ / "out").string() + "'");
  EXPECT_EQ(r.code, 2) << Show(r);
  EXPECT_THAT(r.err, HasSubstr("--set 'duration' is not of the form name=value or node.param=value"));
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "the pipeline ran despite the bad --set";
}

}  // namespace
