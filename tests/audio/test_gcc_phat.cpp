// GCC-PHAT against a peer's test vectors (FrancoisGrondin/fcc, ../shared/data/audio/tdoa_vectors)
// and against analytic delays: integer shifts, and band-limited fractional delays made exactly in
// the frequency domain.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sndfile.h>

#include <cmath>
#include <complex>
#include <random>

#include "gcc.hpp"
#include "percept/dsp/fft.hpp"
#include "percept/harness.hpp"

namespace percept {
namespace {

using ::testing::HasSubstr;

const std::string kData = std::string(PERCEPT_SOURCE_DIR) + "/../shared/data/audio";

class GccPhat : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1); }
};

struct Audio {
  int rate = 0, channels = 0;
  std::vector<std::vector<float>> samples;  // per channel
};

Audio read_audio(const std::string& path) {
  Audio a;
  SF_INFO info{};
  SNDFILE* f = sf_open(path.c_str(), SFM_READ, &info);
  if (f == nullptr) return a;
  std::vector<float> interleaved(static_cast<std::size_t>(info.frames * info.channels));
  sf_readf_float(f, interleaved.data(), info.frames);
  sf_close(f);
  a.rate = info.samplerate;
  a.channels = info.channels;
  a.samples.assign(static_cast<std::size_t>(info.channels), std::vector<float>(static_cast<std::size_t>(info.frames)));
  for (sf_count_t n = 0; n < info.frames; ++n)
    for (int c = 0; c < info.channels; ++c)
      a.samples[static_cast<std::size_t>(c)][static_cast<std::size_t>(n)] = interleaved[static_cast<std::size_t>(n * info.channels + c)];
  return a;
}

// Feeds windows of `window` samples every `hop` to a gcc_phat node and returns its outputs.
NodeHarness run_gcc(const Audio& a, int window, int hop, std::map<std::string, std::string> params) {
  NodeHarness h("gcc_phat", std::move(params));
  const std::size_t length = a.samples[0].size();
  for (std::size_t start = 0; start + static_cast<std::size_t>(window) <= length; start += static_cast<std::size_t>(hop)) {
    AudioFrame f;
    f.sample_rate = a.rate;
    f.channels = a.channels;
    f.first_sample = static_cast<std::int64_t>(start);
    for (const auto& ch : a.samples)
      f.samples.insert(f.samples.end(), ch.begin() + static_cast<std::ptrdiff_t>(start),
                       ch.begin() + static_cast<std::ptrdiff_t>(start) + window);
    h.feed("frames", static_cast<Timestamp>(start) * kNanosPerSecond / a.rate, std::move(f));
  }
  h.run();
  return h;
}

std::vector<double> expected_tdoa(int channels) {
  if (channels == 2) return {0.6};
  if (channels == 4) return {-2.2, 1.3, 0.7, 3.5, 2.9, -0.6};
  return {0.2, -2.4, -3.1, 2.7, 0.4, 0.9, -1.5, -2.6, -3.3, 2.5,  0.2,  0.7, -1.7, -0.7,
          5.1, 2.8,  3.3,  0.9, 5.8, 3.5, 4.0,  1.6,  -2.3, -1.8, -4.2, 0.5, -1.9, -2.4};
}

// The peer's own test: frame 512, hop 256, GCC-PHAT with a 3-point parabola, every pair of every
// frame within ±0.15 sample.
TEST_F(GccPhat, PeerVectorsEveryPairOfEveryFrameWithinFifteenHundredthsOfASample) {
  for (int channels : {2, 4, 8}) {
    const std::string path = kData + "/tdoa_vectors/audio" + std::to_string(channels) + ".wav";
    Audio a = read_audio(path);
    if (a.channels == 0) GTEST_SKIP() << "shared data not found: " << path;
    ASSERT_EQ(a.channels, channels);
    auto h = run_gcc(a, 512, 256, {{"interpolation", "1"}, {"max_lag", "8"}});
    const auto expected = expected_tdoa(channels);
    const auto sets = h.values<TimeDifferences>("tdoa");
    ASSERT_GT(sets.size(), 100u);
    double worst = 0;
    for (const auto& set : sets) {
      ASSERT_EQ(set.pairs.size(), expected.size());
      for (std::size_t p = 0; p < expected.size(); ++p) worst = std::max(worst, std::fabs(set.pairs[p].tau_s * a.rate - expected[p]));
    }
    EXPECT_LE(worst, 0.15) << channels << " channels: worst error " << worst << " sample";
    RecordProperty("worst_error_samples_" + std::to_string(channels), std::to_string(worst));
  }
}

// On a PHAT (sinc-shaped) peak the plain parabola is biased: 0.6 reads as about 0.706. Zero-padding
// the inverse FFT by 16 removes most of the bias.
TEST_F(GccPhat, ParabolaBiasOnThePeerVectorAndItsRemovalByInterpolation) {
  Audio a = read_audio(kData + "/tdoa_vectors/audio2.wav");
  if (a.channels == 0) GTEST_SKIP() << "shared data not found under " << kData;
  auto mean_lag = [&](const std::string& factor) {
    auto h = run_gcc(a, 1024, 512, {{"interpolation", factor}, {"max_lag", "8"}});
    double sum = 0;
    auto sets = h.values<TimeDifferences>("tdoa");
    for (const auto& s : sets) sum += s.pairs[0].tau_s * a.rate;
    return sum / static_cast<double>(sets.size());
  };
  const double plain = mean_lag("1"), fine = mean_lag("16");
  EXPECT_NEAR(plain, 0.706, 0.03);
  EXPECT_NEAR(fine, 0.6, 0.03);
  EXPECT_LT(std::fabs(fine - 0.6), 0.3 * std::fabs(plain - 0.6)) << "plain " << plain << ", factor 16 " << fine;
}

// `source` delayed by `delay` samples, made by a phase ramp over one long FFT: an exact band-limited
// (circular) delay.
std::vector<float> delayed(const std::vector<float>& source, double delay) {
  const std::size_t n = source.size();
  dsp::RealFft fft(n);
  std::vector<std::complex<float>> spectrum(fft.bins());
  fft.forward(source, spectrum);
  for (std::size_t k = 0; k < spectrum.size(); ++k) {
    const double phase = -2.0 * M_PI * static_cast<double>(k) * delay / static_cast<double>(n);
    spectrum[k] *= std::complex<float>(static_cast<float>(std::cos(phase)), static_cast<float>(std::sin(phase)));
  }
  if (n % 2 == 0) spectrum.back() = std::complex<float>(spectrum.back().real(), 0.0f);
  std::vector<float> out(n);
  fft.inverse(spectrum, out);
  return out;
}

// Channel 0 the source, channel 1 the source delayed by `delay` samples.
Audio delayed_pair(const std::vector<float>& source, double delay, int rate) {
  Audio a;
  a.rate = rate;
  a.channels = 2;
  a.samples = {source, delayed(source, delay)};
  return a;
}

std::vector<float> white_noise(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.0f, 0.1f);
  std::vector<float> x(n);
  for (auto& v : x) v = g(rng);
  return x;
}

// Channel 0 (left) lagging channel 1 (right) by τ means a source on the right: θ = arccos(c·τ/d).
TEST_F(GccPhat, IntegerDelaysOfNoiseAreRecoveredExactly) {
  const auto noise = white_noise(16384, 1);
  for (int d : {-6, -3, -1, 0, 2, 5}) {
    Audio a = delayed_pair(noise, -d, 16000);  // channel 1 delayed by −d: channel 0 lags by d
    auto h = run_gcc(a, 1024, 512, {{"interpolation", "1"}, {"max_lag", "8"}});
    ASSERT_EQ(h.values<TimeDifferences>("tdoa").size(), (noise.size() - 1024) / 512 + 1) << "one estimate per block";
    // The correlation maximum sits on the integer lag; the parabola through it and its neighbours
    // moves it by under 0.01 sample, because the taper makes the windowed overlap slightly unequal.
    for (const auto& s : h.values<TimeDifferences>("tdoa")) {
      EXPECT_EQ(std::lround(s.pairs[0].tau_s * 16000), d);
      EXPECT_NEAR(s.pairs[0].tau_s * 16000, d, 0.01) << "delay " << d;
    }
  }
}

double azimuth_error(const Audio& a, double truth_deg) {
  auto h = run_gcc(a, 1024, 512, {{"interpolation", "16"}});
  EXPECT_EQ(h.values<DirectionEstimate>("direction").size(), (a.samples[0].size() - 1024) / 512 + 1) << "one estimate per block";
  double worst = 0;
  for (const auto& d : h.values<DirectionEstimate>("direction")) worst = std::max(worst, std::fabs(d.azimuth_head_deg - truth_deg));
  return worst;
}

// Channel 0 lags by τ = d·cos θ / c (conventions.md).
double lag_for(double theta_deg) { return 0.135 * std::cos(theta_deg * M_PI / 180.0) / 343.0 * 16000.0; }

TEST_F(GccPhat, FractionalDelaysOfNoiseGiveTheAzimuthAtEveryBinCentre) {
  const auto noise = white_noise(32768, 2);
  for (int bin = 0; bin < 18; ++bin) {
    const double theta = 5.0 + 10.0 * bin;
    const double error = azimuth_error(delayed_pair(noise, -lag_for(theta), 16000), theta);
    // Interpolation 16 resolves 1/16 sample, so the lag is off by at most half a step; arccos turns that
    // into an angle that grows toward the ends of the array's axis (at 5°: up to 5°, clamped at 0°).
    const double tau_max = 0.135 / 343.0 * 16000.0, half_step = 0.5 / 16.0, c = std::cos(theta * M_PI / 180.0);
    const auto angle_of = [](double ratio) { return std::acos(std::clamp(ratio, -1.0, 1.0)) * 180.0 / M_PI; };
    const double allowed =
        std::max({0.5, std::fabs(angle_of(c + half_step / tau_max) - theta), std::fabs(angle_of(c - half_step / tau_max) - theta)});
    EXPECT_LE(error, allowed) << "θ = " << theta << "°";
  }
}

TEST_F(GccPhat, FractionalDelaysOfSpeechGiveTheAzimuthInEveryVoicedWindow) {
  Audio speech = read_audio(kData + "/speech/cmu_arctic_us_aew_a0001.wav");
  if (speech.channels == 0) GTEST_SKIP() << "shared data not found under " << kData;
  // Keep the voiced middle of the utterance, and score every window holding speech (its RMS at least
  // a tenth of the loudest window's): a pause has no direction to find. The bounds: 0.5° over
  // 35°–145°, 2° at 15°–25° and 155°–165°, where arccos stretches a lag error.
  std::vector<float> voiced(speech.samples[0].begin() + 8000, speech.samples[0].begin() + 8000 + 16384);
  std::vector<double> rms;
  for (std::size_t start = 0; start + 1024 <= voiced.size(); start += 512) {
    double e = 0;
    for (std::size_t i = start; i < start + 1024; ++i) e += static_cast<double>(voiced[i]) * voiced[i];
    rms.push_back(std::sqrt(e / 1024));
  }
  const double loudest = *std::max_element(rms.begin(), rms.end());
  for (int bin = 1; bin <= 16; ++bin) {
    const double theta = 5.0 + 10.0 * bin;
    const double allowed = theta >= 35.0 && theta <= 145.0 ? 0.5 : 2.0;
    auto h = run_gcc(delayed_pair(voiced, -lag_for(theta), speech.rate), 1024, 512, {{"interpolation", "16"}});
    const auto directions = h.values<DirectionEstimate>("direction");
    ASSERT_EQ(directions.size(), rms.size());
    std::size_t scored = 0;
    for (std::size_t w = 0; w < directions.size(); ++w) {
      if (rms[w] < 0.1 * loudest) continue;
      ++scored;
      EXPECT_LE(std::fabs(directions[w].azimuth_head_deg - theta), allowed) << "θ = " << theta << "°, window " << w;
    }
    EXPECT_GE(scored, directions.size() / 2) << "most of the voiced middle is speech";
  }
}

// lag_of() evaluates the interpolated correlation only around the peak; it must find what zero
// padding the cross-spectrum to N·L bins and searching the whole padded inverse finds.
TEST_F(GccPhat, InterpolationAroundThePeakEqualsZeroPaddingTheSpectrum) {
  const auto noise = white_noise(16384, 4);
  for (int factor : {4, 16}) {
    audio::GccOptions options;
    options.interpolation = factor;
    options.max_lag_samples = 0.135 / 343.0 * 16000;
    audio::Gcc gcc(1024, 16000, options);
    double worst = 0;
    for (double delay : {-5.3, -2.71, -0.4, 0.0, 1.17, 3.9, 6.2}) {
      Audio a = delayed_pair(noise, -delay, 16000);
      for (std::size_t start = 0; start + 1024 <= 16384; start += 2048) {
        std::vector<std::span<const float>> ch = {std::span<const float>(a.samples[0]).subspan(start, 1024),
                                                  std::span<const float>(a.samples[1]).subspan(start, 1024)};
        gcc.analyze(ch, static_cast<double>(start) / 16000);
        std::vector<std::complex<float>> cross;
        gcc.cross_spectrum(0, 1, cross);
        const audio::LagEstimate e = gcc.lag_of(cross);
        // The reference: the whole zero-padded inverse, its maximum within reach, the same parabola.
        gcc.correlate(cross);
        const long reach = static_cast<long>(std::floor(options.max_lag_samples * factor));
        long best = -reach;
        for (long m = -reach; m <= reach; ++m)
          if (gcc.correlation_at(static_cast<double>(m) / factor) > gcc.correlation_at(static_cast<double>(best) / factor)) best = m;
        double offset = 0;
        if (best > -reach && best < reach) {
          const double l = gcc.correlation_at((best - 1.0) / factor), c = gcc.correlation_at(static_cast<double>(best) / factor),
                       r = gcc.correlation_at((best + 1.0) / factor);
          if (l - 2 * c + r < 0) offset = std::clamp(0.5 * (l - r) / (l - 2 * c + r), -0.5, 0.5);
        }
        worst = std::max(worst, std::fabs(e.lag_samples - (static_cast<double>(best) + offset) / factor));
        EXPECT_NEAR(e.peak, gcc.correlation_at(static_cast<double>(best) / factor), 1e-4);
      }
    }
    EXPECT_LT(worst, 1e-3) << "factor " << factor << ": worst difference " << worst << " sample";
  }
}

// SCOT divides by sqrt(G00·G11). With the window's own spectra (psd_smoothing 0) that is
// |X0|·|X1| = |X0·X1*|: PHAT exactly. Smoothed over windows it differs, and still finds the delay.
TEST_F(GccPhat, ScotOnOneWindowsSpectraIsPhatAndSmoothedItIsNot) {
  Audio a = delayed_pair(white_noise(16384, 5), -lag_for(70.0), 16000);
  auto azimuths = [&](std::map<std::string, std::string> params) {
    std::vector<double> out;
    for (const auto& d : run_gcc(a, 1024, 512, std::move(params)).values<DirectionEstimate>("direction")) out.push_back(d.azimuth_head_deg);
    return out;
  };
  const auto phat = azimuths({{"weighting", "phat"}});
  const auto scot_instant = azimuths({{"weighting", "scot"}, {"psd_smoothing", "0"}});
  const auto scot = azimuths({{"weighting", "scot"}});
  ASSERT_EQ(phat.size(), scot.size());
  double same = 0, differs = 0;
  for (std::size_t k = 0; k < phat.size(); ++k) {
    same = std::max(same, std::fabs(phat[k] - scot_instant[k]));
    differs = std::max(differs, std::fabs(phat[k] - scot[k]));
    EXPECT_NEAR(scot[k], 70.0, 0.5);
  }
  EXPECT_LT(same, 1e-3);
  EXPECT_GT(differs, 1e-3);
}

// `source` with every frequency outside [low_hz, high_hz) removed (one long FFT).
std::vector<float> band_limited(const std::vector<float>& source, double low_hz, double high_hz, int rate) {
  const std::size_t n = source.size();
  dsp::RealFft fft(n);
  std::vector<std::complex<float>> spectrum(fft.bins());
  fft.forward(source, spectrum);
  for (std::size_t k = 0; k < spectrum.size(); ++k) {
    const double hz = static_cast<double>(k) * rate / static_cast<double>(n);
    if (hz < low_hz || hz >= high_hz) spectrum[k] = {0.0f, 0.0f};
  }
  std::vector<float> out(n);
  fft.inverse(spectrum, out);
  return out;
}

// A loud interferer at 140° fills 0-5 kHz from the first sample; after the first second a talker at
// 60° adds 5-8 kHz. PHAT whitens every bin alike, so the interferer's five eighths of the band win;
// weighed by speech presence against the first second, the bins the interferer alone fills count
// little and the talker's direction comes out.
TEST_F(GccPhat, NoiseCalibrationLetsATalkerOutweighALouderStationaryInterferer) {
  const int rate = 16000;
  const std::size_t n = 65536;  // 4.1 s
  const Audio interferer = delayed_pair(band_limited(white_noise(n, 11), 0, 5000, rate), -lag_for(140.0), rate);
  Audio talker = delayed_pair(band_limited(white_noise(n, 12), 5000, 8000, rate), -lag_for(60.0), rate);
  Audio mix = interferer;
  for (int c = 0; c < 2; ++c)
    for (std::size_t i = static_cast<std::size_t>(rate); i < n; ++i)
      mix.samples[static_cast<std::size_t>(c)][i] += 0.5f * talker.samples[static_cast<std::size_t>(c)][i];
  auto talking = [&](std::map<std::string, std::string> params) {
    std::vector<double> out;
    const auto h = run_gcc(mix, 1024, 512, std::move(params));
    for (const Packet& p : h.outputs("direction"))
      if (p.timestamp() >= seconds_to_ns(1.2)) out.push_back(p.get<DirectionEstimate>().azimuth_head_deg);
    return out;
  };
  const auto plain = talking({});
  const auto calibrated = talking({{"noise_calibration", "1.0"}});
  ASSERT_FALSE(plain.empty());
  ASSERT_EQ(plain.size(), calibrated.size());
  for (std::size_t k = 0; k < plain.size(); ++k) {
    EXPECT_NEAR(plain[k], 140.0, 5.0) << "PHAT alone, window " << k;  // the talker's bins pull it by about 3°
    EXPECT_NEAR(calibrated[k], 60.0, 3.0) << "calibrated, window " << k;
  }
}

// A talker at 135° and three of its reflections arriving 3–8 ms later from 110–114°, each at 0.8 of
// the direct path's amplitude (the floor, the ceiling, the wall behind: nearer broadside, and close
// enough to each other to stack into one peak higher than the direct path's; in the simulated rooms
// more and weaker ones do). The highest peak reads the stack; the outer peak, the talker. With only
// the direct path both read the talker.
TEST_F(GccPhat, OuterPeakIsTheDirectPathWhereReflectionsStackIntoAHigherOne) {
  const auto noise = white_noise(32768, 31);
  Audio direct = delayed_pair(noise, -lag_for(135.0), 16000);
  Audio room = direct;
  const std::vector<std::pair<double, double>> reflections = {{110.0, 50.0}, {112.0, 90.0}, {114.0, 130.0}};  // azimuth, delay (samples)
  for (const auto& [azimuth, delay] : reflections) {
    const auto left = delayed(noise, delay), right = delayed(noise, delay - lag_for(azimuth));
    for (std::size_t i = 0; i < noise.size(); ++i) {
      room.samples[0][i] += 0.8f * left[i];
      room.samples[1][i] += 0.8f * right[i];
    }
  }
  auto median_azimuth = [](const Audio& a, std::map<std::string, std::string> params) {
    std::vector<double> azimuths;
    for (const auto& d : run_gcc(a, 1024, 512, std::move(params)).values<DirectionEstimate>("direction"))
      azimuths.push_back(d.azimuth_head_deg);
    std::sort(azimuths.begin(), azimuths.end());
    return azimuths[azimuths.size() / 2];
  };
  const std::map<std::string, std::string> outer = {{"outer_peak_ratio", "0.7"}};
  EXPECT_NEAR(median_azimuth(room, {}), 112.0, 3.0) << "the highest peak: the reflections";
  EXPECT_NEAR(median_azimuth(room, outer), 135.0, 2.0) << "the outer peak: the talker";
  EXPECT_NEAR(median_azimuth(direct, outer), 135.0, 0.5) << "the direct path alone";
  EXPECT_NEAR(median_azimuth(direct, {}), 135.0, 0.5) << "the direct path alone, the highest peak";
}

// A word from 60° (300-1500 Hz) begins at 0.5 s while the tail of an earlier sound from 120°, over a
// wider band (1.5-6 kHz), dies away (60 dB in 0.5 s from 0.3 s on: 12 dB down at the onset). PHAT
// gives every bin the same say whatever its power, so the tail's more numerous bins win the windows
// after the onset; with the onset weighting the dying bins count nothing and the word comes out.
TEST_F(GccPhat, OnsetWeightingHearsTheNewWordNotTheDyingTailOfTheLastOne) {
  const int rate = 16000;
  const std::size_t n = 32768;  // 2.05 s
  auto word = white_noise(n, 7), tail = band_limited(white_noise(n, 8), 1500.0, 6000.0, rate);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / rate;
    if (t < 0.5) word[i] = 0.0f;
    if (t > 0.3) tail[i] *= static_cast<float>(std::pow(10.0, -3.0 * (t - 0.3) / 0.5));
  }
  word = band_limited(word, 300.0, 1500.0, rate);
  const auto word_1 = delayed(word, -lag_for(60.0)), tail_1 = delayed(tail, -lag_for(120.0));
  Audio a;
  a.rate = rate;
  a.channels = 2;
  a.samples.assign(2, std::vector<float>(n));
  for (std::size_t i = 0; i < n; ++i) {
    a.samples[0][i] = word[i] + tail[i];
    a.samples[1][i] = word_1[i] + tail_1[i];
  }
  auto median_after_onset = [&](std::map<std::string, std::string> params) {
    std::vector<double> azimuths;
    const auto h = run_gcc(a, 1024, 512, std::move(params));
    for (const Packet& p : h.outputs("direction"))
      if (p.timestamp() >= seconds_to_ns(0.5) && p.timestamp() < seconds_to_ns(0.9))
        azimuths.push_back(p.get<DirectionEstimate>().azimuth_head_deg);
    std::sort(azimuths.begin(), azimuths.end());
    return azimuths.empty() ? 0.0 : azimuths[azimuths.size() / 2];
  };
  EXPECT_NEAR(median_after_onset({}), 120.0, 3.0) << "PHAT alone: the tail";
  EXPECT_NEAR(median_after_onset({{"onset_t60", "0.5"}}), 60.0, 3.0) << "onset-weighted: the word";
}

TEST_F(GccPhat, MonoInputIsAClearError) {
  NodeHarness h("gcc_phat");
  AudioFrame f;
  f.channels = 1;
  f.samples.assign(1024, 0.0f);
  h.feed("frames", 0, f);
  try {
    h.run();
    FAIL() << "a mono frame must fail";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("needs at least 2 channels, got 1"));
  }
}

TEST_F(GccPhat, ZeroMicrophoneDistanceIsRefusedBeforeRunning) {
  EXPECT_THROW(NodeHarness("gcc_phat", {{"mic_distance", "0"}}).run(), InvalidPipeline);
}

}  // namespace
}  // namespace percept
