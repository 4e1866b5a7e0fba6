// pipelines/audio_doa.yaml, run in-process with the real plugins: on its default input (the bundled
// demo recording), and with every variant on a recording folder this test writes, whose truth is the
// azimuth the writer put the source at.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>

#include "audio_test_support.hpp"
#include "percept/runtime/executor.hpp"
#include "percept/runtime/pipeline.hpp"
#include "pipeline_runner.hpp"
#include "recording_writer.hpp"

namespace percept {
namespace {

using ::testing::HasSubstr;

const std::filesystem::path kSource = PERCEPT_SOURCE_DIR;
const std::filesystem::path kPipeline = kSource / "pipelines/audio_doa.yaml";
const std::filesystem::path kDemo = kSource / "config/recordings/doa_demo";

// The bundled demo recording: 3 s, the source at 65° (bin 6) from 1.2 s to 2.9 s.
testing::RecordingSpec demo_spec() { return testing::RecordingSpec{}; }

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t column(const std::string& name) const {
    auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << "no column " << name;
    return static_cast<std::size_t>(it - header.begin());
  }
};

Csv read_csv(const std::filesystem::path& path) {
  Csv csv;
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
  };
  const auto lines = testing::read_lines(path);
  if (lines.empty()) return csv;
  csv.header = split(lines[0]);
  for (std::size_t i = 1; i < lines.size(); ++i) csv.rows.push_back(split(lines[i]));
  return csv;
}

std::filesystem::path run_pipeline(const std::string& variant, std::map<std::string, std::string> variables,
                                   const std::string& tag = "audio_doa") {
  auto out = testing::fresh_temp_dir(tag);
  PipelineRequest request;
  request.path = kPipeline;
  request.variant = variant;
  request.variables = std::move(variables);
  request.variables["out"] = out.string();
  LoadedPipeline loaded = load_pipeline(request);
  Graph graph = build_graph(loaded.file.name, loaded.nodes, testing::test_registry());
  Executor executor(graph, ExecutorOptions{});
  executor.run();
  return out;
}

struct Second {
  double t;
  bool evidence;
  int argmax;
};

std::vector<Second> histogram_seconds(const std::filesystem::path& out) {
  const Csv csv = read_csv(out / "histograms.csv");
  std::vector<Second> seconds;
  for (const auto& row : csv.rows) {
    EXPECT_EQ(row[csv.column("stream")], "audio");
    Second s{std::stod(row[0]), row[csv.column("has_evidence")] == "1", -1};
    double best = -1;
    for (int b = 0; b < 18; ++b) {
      const double p = std::stod(row[csv.column("bin_" + std::to_string(b))]);
      if (p > best) best = p, s.argmax = b;
    }
    seconds.push_back(s);
  }
  return seconds;
}

TEST(AudioDoaPipeline, BundledDemoRecordingIsWhatItsGeneratorWrites) {
  if (std::getenv("PERCEPT_WRITE_DEMO_RECORDING") != nullptr) testing::write_recording(kDemo, demo_spec());
  const testing::Audio bundled = testing::read_wav((kDemo / "audio.wav").string());
  ASSERT_EQ(bundled.channels.size(), 2u) << kDemo << " is missing: regenerate it with PERCEPT_WRITE_DEMO_RECORDING=1";
  const testing::Audio expected = testing::render_recording(demo_spec());
  ASSERT_EQ(bundled.length(), expected.length());
  double worst = 0;
  for (std::size_t c = 0; c < 2; ++c)
    for (std::size_t n = 0; n < expected.length(); ++n)
      worst = std::max(worst, std::fabs(static_cast<double>(bundled.channels[c][n]) - expected.channels[c][n]));
  // 16-bit rounding is half a step; one step more allows for last-bit differences between FFT backends.
  EXPECT_LE(worst, 1.5 / 32768.0) << "regenerate with PERCEPT_WRITE_DEMO_RECORDING=1 if the generator changed on purpose";
  EXPECT_TRUE(std::filesystem::exists(kDemo / "truth.csv"));
  EXPECT_TRUE(std::filesystem::exists(kDemo / "microphones.yaml"));
}

TEST(AudioDoaPipeline, ItsDefaultInputIsTheBundledDemoAndItFindsTheSource) {
  // The default `input` is relative to the project root, where `percept run` is run from.
  const auto before = std::filesystem::current_path();
  std::filesystem::current_path(kSource);
  std::filesystem::path out;
  try {
    out = run_pipeline("", {});
  } catch (...) {
    std::filesystem::current_path(before);
    throw;
  }
  std::filesystem::current_path(before);
  const auto seconds = histogram_seconds(out);
  ASSERT_EQ(seconds.size(), 3u);
  EXPECT_DOUBLE_EQ(seconds[0].t, 1.0);
  EXPECT_FALSE(seconds[0].evidence) << "the first second calibrates the gate";
  for (std::size_t k = 1; k < 3; ++k) {
    EXPECT_TRUE(seconds[k].evidence);
    EXPECT_EQ(seconds[k].argmax, 6) << "65° is in bin 6";
  }
  const Csv est = read_csv(out / "estimates.csv");
  EXPECT_EQ(est.rows.size(), (48000u - 1024u) / 512u + 1u);
}

struct VariantCase {
  std::string variant;
  bool per_window;  // estimates.csv holds one row per window (else one per voiced block)
};

TEST(AudioDoaPipeline, EveryVariantFindsTheSourceOnARecordingTheTestWrites) {
  const auto dir = testing::fresh_temp_dir("recording") / "rec";
  testing::RecordingSpec spec;
  spec.seconds = 4.0;
  spec.source_end = 3.9;
  spec.azimuth_deg = 125.0;  // bin 12
  spec.seed = 7;
  testing::write_recording(dir, spec);
  const std::vector<VariantCase> cases = {{"", true},
                                          {"none", true},
                                          {"scot", true},
                                          {"roth", true},
                                          {"phat_beta", true},
                                          {"interpolation_1", true},
                                          {"srp", true},
                                          {"block", false},
                                          {"block_peak", false},
                                          {"block+scot", false},
                                          {"block+interpolation_1", false}};
  for (const auto& c : cases) {
    SCOPED_TRACE("variant '" + c.variant + "'");
    // No `geometry`: the srp variant reads the recording's own microphones.yaml, as the pipeline says.
    const auto out = run_pipeline(c.variant, {{"input", dir.string()}});
    const auto seconds = histogram_seconds(out);
    ASSERT_EQ(seconds.size(), 4u);
    EXPECT_FALSE(seconds[0].evidence);
    for (std::size_t k = 1; k < 4; ++k) {
      EXPECT_EQ(seconds[k].t, static_cast<double>(k + 1));
      EXPECT_TRUE(seconds[k].evidence);
      EXPECT_EQ(seconds[k].argmax, 12);
    }
    const Csv est = read_csv(out / "estimates.csv");
    ASSERT_EQ(est.rows.size(), c.per_window ? (64000u - 1024u) / 512u + 1u : 3u);
    // Voiced windows (wholly inside the source) find 125°; plain cross-correlation of white noise too.
    std::vector<double> errors;
    for (const auto& row : est.rows) {
      const double t = std::stod(row[0]);
      if (c.per_window && (t < spec.source_start + 0.03 || t + 0.064 > spec.source_end - 0.03)) continue;
      errors.push_back(std::fabs(std::stod(row[est.column("azimuth_head_deg")]) - 125.0));
    }
    std::sort(errors.begin(), errors.end());
    ASSERT_FALSE(errors.empty());
    EXPECT_LE(errors[errors.size() / 2], c.variant.find("interpolation_1") != std::string::npos ? 1.5 : 0.5) << "median error";
  }
}

TEST(AudioDoaPipeline, AMonoRecordingOrAMissingFolderIsAClearError) {
  const auto root = testing::fresh_temp_dir("bad_recording");
  testing::RecordingSpec mono;
  mono.channels = 1;
  testing::write_recording(root / "mono", mono);
  try {
    run_pipeline("", {{"input", (root / "mono").string()}});
    FAIL() << "a mono recording must be refused";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("has 1 channels, but parameter 'expect_channels' is 2"));
  }
  try {
    run_pipeline("", {{"input", (root / "absent").string()}});
    FAIL() << "a missing recording must be refused";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot read"));
    EXPECT_THAT(e.what(), HasSubstr("absent/audio.wav"));
  }
}

}  // namespace
}  // namespace percept
