// The voice-energy gate (algorithms.md §A2) on silence, stationary noise and a speech onset, and its
// false-open rate on a real, non-stationary household noise (../shared/data/audio/noise/).
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <set>

#include "audio_test_support.hpp"
#include "percept/harness.hpp"
#include "pipeline_runner.hpp"

namespace percept {
namespace {

using testing::Audio;

class EnergyGate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1); }
};

std::vector<bool> gate(const Audio& a, std::map<std::string, std::string> params = {}) {
  NodeHarness h("energy_gate", std::move(params));
  testing::feed_windows(h, a, 1024, 512);
  h.run();
  std::vector<bool> open;
  for (const auto& f : h.values<Flag>("voice")) open.push_back(f.value);
  return open;
}

// The branch up to the histograms on a stereo file: every second's histogram.
std::vector<AngleHistogram> branch_histograms(const Audio& a) {
  auto dir = testing::fresh_temp_dir("gate_branch");
  testing::write_wav(dir / "audio.wav", a, false);
  auto run = testing::run_yaml(fmt::format(R"(pipeline: gate_branch
nodes:
  mic: {{type: wav_source, params: {{path: "{}"}}}}
  doa: {{type: gcc_phat, inputs: {{frames: mic.frames}}}}
  gate: {{type: energy_gate, inputs: {{frames: mic.frames}}}}
  hist: {{type: doa_histogram, inputs: {{direction: doa.direction, voice: gate.voice}}}}
  out: {{type: jsonl_sink, inputs: {{in: hist.histogram}}, params: {{path: "${{out}}/h.jsonl"}}}}
)",
                                           (dir / "audio.wav").string()));
  std::vector<AngleHistogram> out;
  for (const auto& line : testing::read_lines(run.out / "h.jsonl")) {
    AngleHistogram h;
    h.has_evidence = line.find("\"has_evidence\":true") != std::string::npos;
    out.push_back(h);
  }
  return out;
}

TEST_F(EnergyGate, DigitalSilenceKeepsTheGateClosedAndTheBranchWithoutEvidence) {
  Audio silence;
  silence.channels.assign(2, std::vector<float>(5 * 16000, 0.0f));
  const auto flags = gate(silence);
  EXPECT_EQ(flags.size(), (5u * 16000 - 1024) / 512 + 1) << "one flag per window";
  for (bool open : flags) EXPECT_FALSE(open);
  const auto hists = branch_histograms(silence);
  ASSERT_EQ(hists.size(), 5u);
  for (const auto& h : hists) EXPECT_FALSE(h.has_evidence);
}

TEST_F(EnergyGate, StationaryNoiseKeepsTheGateClosedAndTheBranchWithoutEvidence) {
  // Independent white noise on each channel at −40 dBFS for 10 s: each window's energy is the floor
  // within ±0.2 dB (2048 samples), far below the 10-dB margin, and again at a 3-dB margin.
  Audio noise;
  noise.channels = {testing::gaussian(10 * 16000, 0.01, 31), testing::gaussian(10 * 16000, 0.01, 32)};
  for (const std::string margin : {"10", "3"}) {
    const auto open = gate(noise, {{"margin_db", margin}});
    ASSERT_EQ(open.size(), (10u * 16000u - 1024u) / 512u + 1u);
    for (std::size_t k = 0; k < open.size(); ++k) EXPECT_FALSE(open[k]) << "window " << k << ", margin " << margin << " dB";
  }
  const auto hists = branch_histograms(noise);
  ASSERT_EQ(hists.size(), 10u);
  for (const auto& h : hists) EXPECT_FALSE(h.has_evidence);
}

double window_energy(const Audio& a, std::size_t start) {
  double sum = 0;
  for (const auto& ch : a.channels)
    for (std::size_t i = start; i < start + 1024; ++i) sum += static_cast<double>(ch[i]) * ch[i];
  return sum / (1024.0 * static_cast<double>(a.channels.size()));
}

TEST_F(EnergyGate, SpeechOnsetOpensTheGate) {
  const Audio speech = testing::read_wav(testing::kSharedAudio + "/speech/cmu_arctic_us_aew_a0001.wav");
  if (speech.channels.empty()) GTEST_SKIP() << "shared data not found under " << testing::kSharedAudio;
  // 1.5 s of microphone noise at −50 dBFS, then the utterance (from 10° ahead-left) over the same noise.
  const std::size_t lead = 24000;
  std::vector<float> clean(lead, 0.0f);
  clean.insert(clean.end(), speech.channels[0].begin(), speech.channels[0].end());
  clean.resize(clean.size() + 8000, 0.0f);
  const Audio voice = testing::pair_from(clean, 100.0);
  Audio mixed = voice;
  const double sigma = 0.00316;
  for (std::size_t c = 0; c < 2; ++c) {
    const auto n = testing::gaussian(mixed.length(), sigma, 33 + static_cast<unsigned>(c));
    for (std::size_t i = 0; i < mixed.length(); ++i) mixed.channels[c][i] += n[i];
  }
  const auto open = gate(mixed);
  // Expectation from the clean speech alone: closed while a window holds no speech; open wherever the
  // speech alone carries 20 times the noise energy (13 dB, 3 dB over the margin).
  std::size_t first_loud = 0, checked_open = 0;
  for (std::size_t k = 0; k < open.size(); ++k) {
    const std::size_t start = k * 512;
    const double speech_energy = window_energy(voice, start);
    if (start + 1024 <= lead) {
      EXPECT_FALSE(open[k]) << "window " << k << " holds no speech";
    }
    if (speech_energy > 20 * sigma * sigma) {
      EXPECT_TRUE(open[k]) << "window " << k << " at " << static_cast<double>(start) / 16000 << " s";
      if (first_loud == 0) first_loud = k;
      ++checked_open;
    }
  }
  ASSERT_GT(first_loud, 0u);
  EXPECT_GT(checked_open, 50u) << "most of the utterance is that loud";
  std::size_t first_open = 0;
  while (first_open < open.size() && !open[first_open]) ++first_open;
  EXPECT_LE(first_open, first_loud) << "the gate opens no later than the first clearly loud window";
  EXPECT_GE(first_open * 512 + 1024, lead) << "and not before the speech starts";
  RecordProperty("onset_s", std::to_string(static_cast<double>(first_open * 512) / 16000));
}

// The dishes recording has no speech, so every open window is a false open. The rate is measured
// here twice: by the gate node, and independently from the samples (mean energy of the windows that
// start in the first second as the floor, a window open above floor + margin).
TEST_F(EnergyGate, FalseOpenRateOnTheDishesRecordingPerMargin) {
  const Audio dishes = testing::read_wav(testing::kSharedAudio + "/noise/doing_the_dishes.wav");
  if (dishes.channels.empty()) GTEST_SKIP() << "shared data not found under " << testing::kSharedAudio;
  ASSERT_EQ(dishes.rate, 16000);
  std::vector<double> energy_db;
  double floor = 0;
  int calibration = 0;
  for (std::size_t start = 0; start + 1024 <= dishes.length(); start += 512) {
    const double e = window_energy(dishes, start);
    energy_db.push_back(10 * std::log10(e + 1e-20));
    if (start < 16000) floor += e, ++calibration;
  }
  const double floor_db = 10 * std::log10(floor / calibration);
  std::string table;
  double previous = 1.0;
  std::map<int, double> rates;
  for (int margin : {0, 3, 6, 10, 15, 20, 25, 30}) {
    const auto open = gate(dishes, {{"margin_db", std::to_string(margin)}});
    ASSERT_EQ(open.size(), energy_db.size());
    std::size_t opened = 0, expected = 0, after = 0;
    std::set<std::size_t> seconds_with_evidence;  // what doa_histogram would report as audio evidence
    for (std::size_t k = static_cast<std::size_t>(calibration); k < open.size(); ++k) {
      ++after;
      opened += open[k] ? 1 : 0;
      expected += energy_db[k] > floor_db + margin ? 1 : 0;
      if (open[k]) seconds_with_evidence.insert(k * 512 / 16000);
    }
    EXPECT_EQ(opened, expected) << "margin " << margin << " dB";
    const double rate = static_cast<double>(opened) / static_cast<double>(after);
    const double seconds_total = std::floor(static_cast<double>(dishes.length()) / 16000) - 1;  // after calibration
    const double second_rate = static_cast<double>(seconds_with_evidence.size()) / seconds_total;
    EXPECT_LE(rate, previous) << "a higher margin never opens more";
    previous = rate;
    rates[margin] = rate;
    table += fmt::format("\n  {:>2} dB: {:.4f} of windows, {:.3f} of seconds", margin, rate, second_rate);
    RecordProperty("false_open_windows_margin_" + std::to_string(margin) + "dB", fmt::format("{:.4f}", rate));
    RecordProperty("false_open_seconds_margin_" + std::to_string(margin) + "dB", fmt::format("{:.3f}", second_rate));
  }
  std::cout << "dishes: floor " << floor_db << " dBFS over the first second; false-open rate per margin:" << table << "\n";
  // The clatter is non-stationary: at a 3-dB margin, which stationary noise never crosses (above), it
  // opens the gate; the default 10-dB margin keeps false opens to under 5% of the windows.
  EXPECT_GT(rates[3], 0.01);
  EXPECT_LT(rates[10], 0.05);
  EXPECT_GT(rates[0], rates[10]);
}

}  // namespace
}  // namespace percept
