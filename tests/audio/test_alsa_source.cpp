// alsa_source. The real capture path runs through ALSA itself, on a `type file` PCM defined in a
// private configuration (platform-facts.md, "ALSA without hardware"): the samples written to the raw
// file must come back exactly, frame by frame. Overruns and a vanishing device cannot be produced
// that way, so they are injected at the thin PcmCapture layer with a scripted device.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <functional>

#include "alsa_source.hpp"
#include "audio_test_support.hpp"
#include "percept/harness.hpp"
#include "pipeline_runner.hpp"

namespace percept {
namespace {

using testing::fresh_temp_dir;
using ::testing::HasSubstr;

class AlsaSourceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1); }
};

// The value of channel c at device sample k: distinct per sample and channel, exact in 16 bits.
std::int16_t ramp(std::int64_t k, int c) { return static_cast<std::int16_t>((k * 7 + c * 1001) % 20000 - 10000); }

// An ALSA configuration with one capture PCM, `name`, reading `raw` (interleaved samples) and
// discarding nothing: a `null` slave.
std::filesystem::path write_file_pcm(const std::filesystem::path& dir, const std::string& name, const std::filesystem::path& raw) {
  auto conf = dir / "asound.conf";
  std::ofstream(conf) << "pcm." << name << " {\n  type file\n  slave.pcm { type null }\n  infile \"" << raw.string()
                      << "\"\n  file \"/dev/null\"\n  format \"raw\"\n}\n";
  return conf;
}

template <class T>
std::filesystem::path write_raw(const std::filesystem::path& path, const std::vector<T>& interleaved) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(interleaved.data()), static_cast<std::streamsize>(interleaved.size() * sizeof(T)));
  return path;
}

std::vector<std::int16_t> ramp_s16(std::int64_t frames, int channels) {
  std::vector<std::int16_t> x;
  for (std::int64_t k = 0; k < frames; ++k)
    for (int c = 0; c < channels; ++c) x.push_back(ramp(k, c));
  return x;
}

TEST_F(AlsaSourceTest, FilePcmCaptureReturnsEverySampleExactlyWithSampleCountTimestamps) {
  auto dir = fresh_temp_dir("alsa_file");
  auto conf = write_file_pcm(dir, "percept_test", write_raw(dir / "in.raw", ramp_s16(24000, 2)));
  NodeHarness h("alsa_source", {{"device", "percept_test"}, {"alsa_config", conf.string()}, {"duration", "1.0"}});
  h.run();
  const auto& frames = h.outputs("frames");
  // 1 s = 16000 samples: windows of 1024 starting every 512 while they fit: (16000 − 1024) / 512 + 1.
  ASSERT_EQ(frames.size(), 30u);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto& f = frames[k].get<AudioFrame>();
    const std::int64_t first = static_cast<std::int64_t>(k) * 512;
    EXPECT_EQ(frames[k].timestamp(), first * kNanosPerSecond / 16000);
    EXPECT_EQ(f.first_sample, first);
    ASSERT_EQ(f.channels, 2);
    ASSERT_EQ(f.frames(), 1024u);
    EXPECT_EQ(f.sample_rate, 16000);
    for (int c = 0; c < 2; ++c)
      for (std::size_t i = 0; i < 1024; ++i)
        ASSERT_EQ(f.channel(c)[i], static_cast<float>(ramp(first + static_cast<std::int64_t>(i), c)) / 32768.0f)
            << "frame " << k << ", channel " << c << ", sample " << i;
  }
  EXPECT_TRUE(h.outputs("events").empty()) << "no overrun on an emulated device";
}

TEST_F(AlsaSourceTest, FilePcmCaptureOfThirtyTwoBitAndFloatFormats) {
  auto dir = fresh_temp_dir("alsa_formats");
  std::vector<std::int32_t> s32;
  std::vector<float> f32;
  for (std::int64_t k = 0; k < 4000; ++k)
    for (int c = 0; c < 3; ++c) {
      s32.push_back(static_cast<std::int32_t>(ramp(k, c)) * 65536 + 3);
      f32.push_back(static_cast<float>(ramp(k, c)) / 16384.0f);
    }
  for (const std::string format : {"s32", "float"}) {
    auto raw = format == "s32" ? write_raw(dir / "s32.raw", s32) : write_raw(dir / "f32.raw", f32);
    auto sub = dir / format;
    std::filesystem::create_directories(sub);
    auto conf = write_file_pcm(sub, "cap", raw);
    NodeHarness h("alsa_source", {{"device", "cap"},
                                  {"alsa_config", conf.string()},
                                  {"channels", "3"},
                                  {"format", format},
                                  {"window", "1000"},
                                  {"hop", "1000"},
                                  {"duration", "0.25"}});
    h.run();
    const auto frames = h.values<AudioFrame>("frames");
    ASSERT_EQ(frames.size(), 4u) << format;
    for (std::size_t k = 0; k < frames.size(); ++k)
      for (int c = 0; c < 3; ++c)
        for (std::size_t i = 0; i < 1000; i += 37) {
          const std::size_t n = k * 1000 + i;
          const float expected = format == "s32"
                                     ? static_cast<float>(static_cast<double>(s32[n * 3 + static_cast<std::size_t>(c)]) / 2147483648.0)
                                     : f32[n * 3 + static_cast<std::size_t>(c)];
          ASSERT_EQ(frames[k].channel(c)[i], expected) << format << " frame " << k << " channel " << c << " sample " << i;
        }
  }
}

TEST_F(AlsaSourceTest, FilePcmPastItsEndGivesSilenceAndTheDurationStillEndsTheSource) {
  auto dir = fresh_temp_dir("alsa_eof");
  auto conf = write_file_pcm(dir, "short_file", write_raw(dir / "in.raw", ramp_s16(3000, 2)));
  NodeHarness h("alsa_source", {{"device", "short_file"}, {"alsa_config", conf.string()}, {"hop", "1024"}, {"duration", "0.5"}});
  h.run();
  const auto frames = h.values<AudioFrame>("frames");
  ASSERT_EQ(frames.size(), 7u);  // 8000 samples: 7 whole windows of 1024
  // Frame 2 covers samples 2048–3071: the file ends at 3000, the device then delivers zeros.
  EXPECT_EQ(frames[2].channel(1)[3000 - 2048 - 1], static_cast<float>(ramp(2999, 1)) / 32768.0f);
  for (std::size_t k = 3; k < frames.size(); ++k)
    for (float s : frames[k].samples) ASSERT_EQ(s, 0.0f) << "frame " << k;
}

TEST_F(AlsaSourceTest, AHopLongerThanTheWindowSkipsTheSamplesBetween) {
  auto dir = fresh_temp_dir("alsa_hop");
  auto conf = write_file_pcm(dir, "cap", write_raw(dir / "in.raw", ramp_s16(16000, 2)));
  NodeHarness h("alsa_source",
                {{"device", "cap"}, {"alsa_config", conf.string()}, {"window", "300"}, {"hop", "1000"}, {"duration", "0.5"}});
  h.run();
  const auto& frames = h.outputs("frames");
  ASSERT_EQ(frames.size(), 8u);  // starts 0, 1000, ..., 7000 (+300 ≤ 8000)
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto& f = frames[k].get<AudioFrame>();
    EXPECT_EQ(f.first_sample, static_cast<std::int64_t>(k) * 1000);
    EXPECT_EQ(f.channel(0)[0], static_cast<float>(ramp(f.first_sample, 0)) / 32768.0f) << "frame " << k;
    EXPECT_EQ(f.channel(1)[299], static_cast<float>(ramp(f.first_sample + 299, 1)) / 32768.0f) << "frame " << k;
  }
}

TEST_F(AlsaSourceTest, AnUnknownDeviceOrConfigurationIsAClearError) {
  auto dir = fresh_temp_dir("alsa_unknown");
  auto conf = write_file_pcm(dir, "cap", write_raw(dir / "in.raw", ramp_s16(100, 2)));
  auto expect_error = [](std::map<std::string, std::string> params, const std::string& what) {
    try {
      NodeHarness(std::string("alsa_source"), std::move(params)).run();
      ADD_FAILURE() << "expected an error containing: " << what;
    } catch (const RunError& e) {
      EXPECT_THAT(e.what(), HasSubstr(what));
    }
  };
  expect_error({{"device", "no_such_pcm"}, {"alsa_config", conf.string()}}, "cannot open capture device 'no_such_pcm'");
  expect_error({{"device", "cap"}, {"alsa_config", (dir / "missing.conf").string()}}, "cannot read the ALSA configuration");
  std::ofstream(dir / "broken.conf") << "pcm.cap { type file";
  expect_error({{"device", "cap"}, {"alsa_config", (dir / "broken.conf").string()}}, "does not parse");
  expect_error({{"device", "cap"}, {"alsa_config", conf.string()}, {"duration", "0.01"}}, "fewer than one window of 1024");
}

TEST_F(AlsaSourceTest, ANonFiniteSampleFromAFloatDeviceIsAClearError) {
  auto dir = fresh_temp_dir("alsa_nan");
  std::vector<float> raw(2 * 4000, 0.01f);
  raw[2 * 1500 + 1] = NAN;
  auto conf = write_file_pcm(dir, "cap", write_raw(dir / "in.raw", raw));
  try {
    NodeHarness("alsa_source", {{"device", "cap"}, {"alsa_config", conf.string()}, {"format", "float"}, {"duration", "0.2"}}).run();
    FAIL() << "a NaN from the device must stop the run";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("capture device 'cap' delivered a non-finite sample (channel 1, sample 1500)"));
  }
}

// The live path end to end: a delayed noise pair captured through ALSA gives the azimuth.
TEST_F(AlsaSourceTest, CapturedAudioGoesThroughTheDirectionOfArrivalBranch) {
  auto dir = fresh_temp_dir("alsa_doa");
  const auto a = testing::pair_from(testing::gaussian(32768, 0.1, 5), 65.0);
  std::vector<std::int16_t> raw;
  for (std::size_t n = 0; n < a.length(); ++n)
    for (const auto& ch : a.channels) raw.push_back(static_cast<std::int16_t>(std::lround(ch[n] * 32768.0)));
  auto conf = write_file_pcm(dir, "mic", write_raw(dir / "in.raw", raw));
  auto run = testing::run_yaml(fmt::format(R"(pipeline: live_doa
nodes:
  mic: {{type: alsa_source, params: {{device: mic, alsa_config: "{}", duration: 2.0}}}}
  doa: {{type: gcc_phat, inputs: {{frames: mic.frames}}}}
  out: {{type: csv_sink, inputs: {{in: doa.direction}}, params: {{path: "${{out}}/estimates.csv"}}}}
)",
                                           conf.string()));
  const auto lines = testing::read_lines(run.out / "estimates.csv");
  ASSERT_EQ(lines.size(), 1u + 61u);  // header + (32000 − 1024) / 512 + 1 windows
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const double azimuth = std::stod(lines[i].substr(lines[i].find(',') + 1));
    EXPECT_NEAR(azimuth, 65.0, 0.5) << lines[i];
  }
}

// A device that plays a script: runs of samples (values ramp(k, c) on the device's own clock k),
// overruns that lose some samples, and errors.
struct Step {
  long frames = 0;        // > 0: deliver this many frames
  int error = 0;          // < 0: read() returns it
  std::int64_t lost = 0;  // for an overrun: samples the device skips (recover() reports them)
  int recover_result = 0;
};

class ScriptedPcm final : public audio::PcmCapture {
 public:
  ScriptedPcm(std::vector<Step> script, int channels) : script_(std::move(script)), channels_(channels) {}
  long read(float* out, long frames) override {
    if (step_ >= script_.size()) return -ENODEV;
    Step& s = script_[step_];
    if (s.error < 0) return s.error;
    const long n = std::min(frames, s.frames);
    for (long i = 0; i < n; ++i)
      for (int c = 0; c < channels_; ++c) out[i * channels_ + c] = static_cast<float>(ramp(clock_ + i, c)) / 32768.0f;
    clock_ += n;
    s.frames -= n;
    if (s.frames == 0) ++step_;
    return n;
  }
  int recover(int error, std::int64_t& lost) override {
    Step& s = script_[step_];
    EXPECT_EQ(error, s.error);
    lost = s.lost;
    clock_ += s.lost;
    ++step_;
    ++recoveries;
    return s.recover_result;
  }
  std::string describe() const override { return "scripted"; }
  int recoveries = 0;

 private:
  std::vector<Step> script_;
  int channels_;
  std::size_t step_ = 0;
  std::int64_t clock_ = 0;
};

NodeHarness scripted(std::vector<Step> script, std::map<std::string, std::string> params = {}) {
  params.emplace("device", "fake");
  NodeFactory factory{audio::AlsaSource::contract(), [script] {
                        return std::make_unique<audio::AlsaSource>(
                            [script](const audio::PcmConfig& c) { return std::make_unique<ScriptedPcm>(script, c.channels); });
                      }};
  return NodeHarness(factory, std::move(params));
}

// Every frame holds consecutive device samples starting at its first_sample: none spans a gap.
void expect_contiguous(const AudioFrame& f) {
  for (int c = 0; c < f.channels; ++c)
    for (std::size_t i = 0; i < f.frames(); ++i)
      ASSERT_EQ(f.channel(c)[i], static_cast<float>(ramp(f.first_sample + static_cast<std::int64_t>(i), c)) / 32768.0f)
          << "frame at sample " << f.first_sample << ", channel " << c << ", sample " << i;
}

TEST_F(AlsaSourceTest, OverrunsAreCountedLoggedAndRecoveredWithTimestampsOnTheDeviceClock) {
  // 1800 samples, an overrun losing 700, 3000 samples, an overrun losing 100, then enough to finish.
  auto h = scripted({{1800}, {0, -EPIPE, 700}, {3000}, {0, -EPIPE, 100}, {20000}}, {{"duration", "1.0"}, {"period", "256"}});
  ::testing::internal::CaptureStderr();
  h.run();
  const std::string log = ::testing::internal::GetCapturedStderr();
  EXPECT_THAT(log, HasSubstr("overrun 1 at sample 1800"));
  EXPECT_THAT(log, HasSubstr("about 700 samples lost"));
  EXPECT_THAT(log, HasSubstr("overrun 2 at sample 5500"));
  EXPECT_THAT(log, HasSubstr("2 overruns on 'fake', about 800 samples lost in all"));
  const auto& events = h.outputs("events");
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].get<Event>().name, "overrun");
  EXPECT_EQ(events[0].timestamp(), 2500 * kNanosPerSecond / 16000) << "stamped at the first sample after the gap";
  EXPECT_EQ(events[1].timestamp(), 5600 * kNanosPerSecond / 16000);
  // Windows: 0 and 512 before the first gap (1800 − 1024 = 776 ≥ 512, < 1024); then from 2500 every
  // 512 while they end by 5500: 2500 … 4036; then from 5600 while they end by 16000.
  std::vector<std::int64_t> expected;
  for (std::int64_t s = 0; s + 1024 <= 1800; s += 512) expected.push_back(s);
  for (std::int64_t s = 2500; s + 1024 <= 5500; s += 512) expected.push_back(s);
  for (std::int64_t s = 5600; s + 1024 <= 16000; s += 512) expected.push_back(s);
  const auto& frames = h.outputs("frames");
  ASSERT_EQ(frames.size(), expected.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto& f = frames[k].get<AudioFrame>();
    EXPECT_EQ(f.first_sample, expected[k]);
    EXPECT_EQ(frames[k].timestamp(), expected[k] * kNanosPerSecond / 16000);
    expect_contiguous(f);
  }
}

TEST_F(AlsaSourceTest, AVanishingDeviceEndsTheRunWithAClearErrorAfterTheFramesBeforeIt) {
  auto h = scripted({{5000}, {0, -ENODEV}});
  try {
    h.run();
    FAIL() << "a vanished device must end the run with an error";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("capture device 'fake' disappeared at sample 5000"));
    EXPECT_THAT(e.what(), HasSubstr(std::strerror(ENODEV)));
  }
  // Windows that ended before the loss were delivered: starts 0 … 3584 (+1024 ≤ 5000).
  const auto& frames = h.outputs("frames");
  ASSERT_EQ(frames.size(), 8u);
  for (const auto& p : frames) expect_contiguous(p.get<AudioFrame>());
}

TEST_F(AlsaSourceTest, FailedRecoveryAndOtherReadErrorsAreClearErrors) {
  try {
    scripted({{2000}, {0, -EPIPE, 10, -EBADFD}}).run();
    FAIL();
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("could not recover from an overrun at sample 2000"));
  }
  try {
    scripted({{2000}, {0, -EINVAL}}).run();
    FAIL();
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("reading from capture device 'fake' failed at sample 2000"));
  }
}

TEST_F(AlsaSourceTest, AnOverrunRightBeforeTheEndStopsCleanly) {
  // The gap leaves fewer samples than a window before `duration`: no frame after it, no error.
  auto h = scripted({{1100}, {0, -EPIPE, 14500}, {5000}}, {{"duration", "1.0"}});
  ::testing::internal::CaptureStderr();
  h.run();
  ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(h.outputs("frames").size(), 1u);
  EXPECT_EQ(h.outputs("events").size(), 1u);
}

}  // namespace
}  // namespace percept
