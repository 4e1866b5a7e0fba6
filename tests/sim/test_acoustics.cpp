// Image-source RIRs, the fractional delay, the high-pass filter and the Schroeder fit, against
// geometry and closed-form results (Allen & Berkley 1979; Sabine; Eyring).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

#include "acoustics/fractional_delay.hpp"
#include "acoustics/image_source.hpp"
#include "acoustics/room.hpp"
#include "acoustics/schroeder.hpp"
#include "rir_measure.hpp"

namespace percept::acoustics {
namespace {

using testing::measure_impulse;

constexpr int kRate = 16000;
constexpr double kC = 343.0;
const Vec3 kRoomSize{6, 5, 3};

// The robot head (conventions.md): channel 0 the left microphone, channel 1 the right one, 0.135 m
// apart on the head's x axis, here the room's x axis; azimuth 0° = right (+x), 90° = ahead (+y).
struct Head {
  Vec3 centre;
  Vec3 left() const { return {centre.x - 0.0675, centre.y, centre.z}; }
  Vec3 right() const { return {centre.x + 0.0675, centre.y, centre.z}; }
  Vec3 at(double azimuth_deg, double range) const {
    const double a = azimuth_deg * std::numbers::pi / 180;
    return {centre.x + range * std::cos(a), centre.y + range * std::sin(a), centre.z};
  }
};

RirConfig plain_config() {
  RirConfig c;
  c.sample_rate = kRate;
  c.speed_of_sound = kC;
  c.high_pass = false;  // the filter's phase would shift the delays this file measures
  return c;
}

// The impulse expected at `delay`, measured on the 91 samples around it (the 81-tap window and margin).
testing::Impulse measure_around(const std::vector<float>& rir, double delay) {
  const std::size_t first = static_cast<std::size_t>(std::floor(delay)) - 45;
  return measure_impulse(std::span<const float>(rir).subspan(first, 91), first);
}

TEST(Room, EachFormulaInvertsToItsTarget) {
  const double v = 90, s = 126;
  for (double t60 : {0.2, 0.4, 0.6, 0.8}) {
    const auto sabine = ShoeboxRoom::from_t60(kRoomSize, t60, T60Formula::kSabine);
    const auto eyring = ShoeboxRoom::from_t60(kRoomSize, t60, T60Formula::kEyring);
    // Sabine: T = 0.1611·V / (S·α) at c = 343 m/s; Eyring: T = 0.1611·V / (−S·ln(1 − α)).
    EXPECT_NEAR(sabine.absorption(kFloor), 24 * std::log(10.0) * v / (kC * s * t60), 1e-12);
    EXPECT_NEAR(eyring.absorption(kFloor), 1 - std::exp(-24 * std::log(10.0) * v / (kC * s * t60)), 1e-12);
    EXPECT_NEAR(sabine.predicted_t60(T60Formula::kSabine), t60, 1e-12);
    EXPECT_NEAR(eyring.predicted_t60(T60Formula::kEyring), t60, 1e-12);
    EXPECT_LT(eyring.absorption(kFloor), sabine.absorption(kFloor));
    const auto lattice = ShoeboxRoom::from_t60(kRoomSize, t60, T60Formula::kImageLattice);
    EXPECT_NEAR(lattice.predicted_t60(T60Formula::kImageLattice), t60, 1e-6 * t60);
    // The lattice decays no faster than its mean direction (Jensen), which is Eyring: it needs more absorption.
    EXPECT_GT(lattice.absorption(kFloor), eyring.absorption(kFloor));
  }
  // A cube's walls are all alike, yet the lattice decay still differs from Eyring's: directions along
  // an axis meet one wall per L, diagonal ones √3 per L.
  const auto cube = ShoeboxRoom::from_absorption({4, 4, 4}, 0.2);
  EXPECT_GT(cube.predicted_t60(T60Formula::kImageLattice), cube.predicted_t60(T60Formula::kEyring));
  EXPECT_THROW(ShoeboxRoom::from_t60({20, 20, 20}, 0.1, T60Formula::kSabine), std::invalid_argument);
  EXPECT_NO_THROW(ShoeboxRoom::from_t60({20, 20, 20}, 0.1, T60Formula::kEyring));
  EXPECT_EQ(ShoeboxRoom::from_t60(kRoomSize, 0, T60Formula::kEyring).reflection[kCeiling], 0.0);
}

TEST(FractionalDelay, PhaseSlopeGivesTheRequestedDelay) {
  const FractionalDelay fd(81);
  for (double delay : {100.0, 100.25, 100.5, 100.73, 100.999, 101.0 / 3.0 + 60}) {
    std::vector<float> h(200, 0.0f);
    fd.add(h, delay, 1.0);
    int nonzero = 0;
    for (float v : h) nonzero += v != 0.0f;
    EXPECT_LE(nonzero, 81);
    const auto m = measure_impulse(h, 0);
    EXPECT_NEAR(m.delay, delay, 1e-3);
    EXPECT_NEAR(m.amplitude, 1.0, 5e-3);
  }
}

TEST(FractionalDelay, TabulatedTapsMatchTheExactWindowedSinc) {
  const FractionalDelay fd(81);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(50.0, 60.0);
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double delay = u(rng);
    std::vector<float> h(120, 0.0f);
    fd.add(h, delay, 1.0);
    for (std::size_t n = 0; n < h.size(); ++n) {
      const double t = static_cast<double>(n) - delay;
      // The closed form, evaluated here: ½(1 + cos(2πt/T))·sin(πt)/(πt) inside the window.
      const double expected = std::fabs(t) < 40.5 ? 0.5 * (1 + std::cos(2 * std::numbers::pi * t / 81)) * std::sin(std::numbers::pi * t) /
                                                        (std::numbers::pi * t)
                                                  : 0.0;
      worst = std::max(worst, std::fabs(h[n] - expected));
    }
  }
  EXPECT_LT(worst, 1e-5);
  // Integer delays are exact impulses.
  std::vector<float> h(100, 0.0f);
  fd.add(h, 50.0, 2.0);
  for (std::size_t n = 0; n < h.size(); ++n) EXPECT_EQ(h[n], n == 50 ? 2.0f : 0.0f) << n;
}

TEST(ImageSource, DirectPathDelayAtEachMicrophoneMatchesGeometry) {
  // Anechoic: only the direct path, so the whole RIR is one band-limited impulse.
  RirConfig config = plain_config();
  config.max_order = 0;
  const ImageSourceModel model(ShoeboxRoom::from_t60(kRoomSize, 0.4, T60Formula::kEyring), config);
  const Head head{{3.0, 2.0, 1.2}};
  double worst = 0;
  for (double azimuth = 5; azimuth < 180; azimuth += 10) {
    for (double range : {0.7, 1.5, 2.7}) {
      const Vec3 source = head.at(azimuth, range);
      for (const Vec3& mic : {head.left(), head.right()}) {
        const auto rir = model.rir(source, mic);
        const double expected = static_cast<double>(model.lead()) + distance(source, mic) / kC * kRate;
        const auto m = measure_around(rir, expected);
        worst = std::max(worst, std::fabs(m.delay - expected));
        ASSERT_NEAR(m.delay, expected, 0.05) << "azimuth " << azimuth << " range " << range;
      }
    }
  }
  std::printf("direct-path delay, anechoic: worst error %.2e samples over 108 source–microphone pairs\n", worst);
}

TEST(ImageSource, DirectPathDelayHoldsInAReverberantRoom) {
  // Full order, T60 0.4 s. At the room's centre with the source 1 m away the first reflection arrives
  // more than one fractional-delay window after the direct sound, so the window holds the direct
  // impulse alone; the reflections-only RIR (order ≥ 1) confirms that.
  RirConfig config = plain_config();
  const auto room = ShoeboxRoom::from_t60(kRoomSize, 0.4, T60Formula::kEyring);
  const ImageSourceModel model(room, config);
  RirConfig reflections = config;
  reflections.min_order = 1;
  const ImageSourceModel echoes(room, reflections);
  const Head head{{3.0, 2.5, 1.5}};
  double worst = 0;
  for (double azimuth : {15.0, 55.0, 95.0, 135.0, 175.0}) {
    const Vec3 source = head.at(azimuth, 1.0);
    for (const Vec3& mic : {head.left(), head.right()}) {
      const auto rir = model.rir(source, mic);
      const auto echo = echoes.rir(source, mic);
      const double expected = static_cast<double>(model.lead()) + distance(source, mic) / kC * kRate;
      const auto first = static_cast<std::size_t>(std::floor(expected)) - 45;
      for (std::size_t i = first; i < first + 91; ++i) ASSERT_EQ(echo[i], 0.0f) << "a reflection reaches the window";
      const auto m = measure_around(rir, expected);
      worst = std::max(worst, std::fabs(m.delay - expected));
      EXPECT_NEAR(m.delay, expected, 0.05) << "azimuth " << azimuth;
      EXPECT_NEAR(m.amplitude, 1 / (4 * std::numbers::pi * distance(source, mic)), 1e-3 / (4 * std::numbers::pi));
    }
  }
  std::printf("direct-path delay, T60 0.4 s: worst error %.2e samples\n", worst);
}

TEST(ImageSource, AnechoicAmplitudeFallsAsOneOverR) {
  const ImageSourceModel model(ShoeboxRoom::from_absorption({12, 10, 4}, 1.0), plain_config());
  const Vec3 mic{1, 5, 2};
  for (double r : {0.25, 0.5, 1.0, 2.0, 4.0, 8.0}) {
    const Vec3 source{1 + r, 5, 2};
    const auto rir = model.rir(source, mic);
    const double delay = static_cast<double>(model.lead()) + r / kC * kRate;
    const auto m = measure_around(rir, delay);
    // Nothing but the direct path: absorption 1 leaves no image.
    const auto first = static_cast<std::size_t>(std::floor(delay)) - 45;
    double outside = 0;
    for (std::size_t i = 0; i < rir.size(); ++i)
      if (i < first || i >= first + 91) outside = std::max(outside, static_cast<double>(std::fabs(rir[i])));
    EXPECT_EQ(outside, 0.0);
    EXPECT_NEAR(m.amplitude * 4 * std::numbers::pi * r, 1.0, 2e-3) << "r = " << r;
    EXPECT_NEAR(m.delay, delay, 0.01) << "r = " << r;
    std::printf("anechoic r = %.2f m: amplitude·4πr = %.6f\n", r, m.amplitude * 4 * std::numbers::pi * r);
  }
  // Order 0 in a reverberant room is the same RIR as absorption 1.
  RirConfig order0 = plain_config();
  order0.max_order = 0;
  order0.length = model.length();
  const ImageSourceModel limited(ShoeboxRoom::from_absorption({12, 10, 4}, 0.1), order0);
  const auto a = model.rir({3, 4, 1}, mic), b = limited.rir({3, 4, 1}, mic);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0);
}

TEST(ImageSource, EachFirstOrderReflectionComesFromTheMirroredSource) {
  // One reflective wall at a time (β = 1), the others absorbing: the RIR is the direct impulse plus one
  // impulse from the source mirrored in that wall, at its distance and with amplitude 1/(4π·d).
  const Vec3 size{6, 5, 3}, source{2.0, 3.0, 1.5}, mic{3.0, 2.5, 1.5};
  const Vec3 mirrored[6] = {{-2.0, 3.0, 1.5}, {10.0, 3.0, 1.5}, {2.0, -3.0, 1.5}, {2.0, 7.0, 1.5}, {2.0, 3.0, -1.5}, {2.0, 3.0, 4.5}};
  for (int wall = 0; wall < 6; ++wall) {
    std::array<double, 6> absorption;
    absorption.fill(1.0);
    absorption[static_cast<std::size_t>(wall)] = 0.0;
    RirConfig config = plain_config();
    config.length = 1200;
    const ImageSourceModel model(ShoeboxRoom::from_absorption(size, absorption), config);
    const auto rir = model.rir(source, mic);
    const double d = distance(mirrored[wall], mic), delay = static_cast<double>(model.lead()) + d / kC * kRate;
    ASSERT_GT((d - distance(source, mic)) / kC * kRate, 91) << "the test needs the two impulses apart";
    const auto m = measure_around(rir, delay);
    EXPECT_NEAR(m.delay, delay, 0.01) << "wall " << wall;
    EXPECT_NEAR(m.amplitude * 4 * std::numbers::pi * d, 1.0, 3e-3) << "wall " << wall;
  }
}

TEST(ImageSource, ImageCountPerOrderIsTheLatticeCount) {
  // The images of order exactly o correspond to the points of Z³ with |i|+|j|+|k| = o: 4o² + 2 of
  // them for o ≥ 1, so 1 + Σ (4o² + 2) up to order N.
  RirConfig config = plain_config();
  config.length = 40000;  // every image of order ≤ 6 arrives within it
  for (int n = 0; n <= 6; ++n) {
    config.max_order = n;
    const ImageSourceModel model(ShoeboxRoom::from_absorption(kRoomSize, 0.3), config);
    std::vector<float> rir(model.length());
    const std::size_t count = model.add_rir({1, 2, 1}, {4, 4, 2}, rir);
    std::size_t expected = 1;
    for (int o = 1; o <= n; ++o) expected += static_cast<std::size_t>(4 * o * o + 2);
    EXPECT_EQ(count, expected) << "order " << n;
  }
}

TEST(ImageSource, HighPassBlocksDcAndPassesSpeech) {
  std::vector<float> dc(8000, 1.0f);
  allen_berkley_high_pass(dc, 100, kRate);
  EXPECT_LT(std::fabs(dc.back()), 1e-4);
  for (double f : {1000.0, 3000.0}) {
    std::vector<float> sine(8000);
    for (std::size_t i = 0; i < sine.size(); ++i) sine[i] = static_cast<float>(std::sin(2 * std::numbers::pi * f * i / kRate));
    allen_berkley_high_pass(sine, 100, kRate);
    float peak = 0;
    for (std::size_t i = 4000; i < sine.size(); ++i) peak = std::max(peak, std::fabs(sine[i]));
    EXPECT_NEAR(peak, 1.0, 0.03) << f << " Hz";
  }
  // A high-passed RIR sums to (almost) zero: its DC is gone.
  RirConfig config = plain_config();
  config.high_pass = true;
  const ImageSourceModel model(ShoeboxRoom::from_t60(kRoomSize, 0.3, T60Formula::kEyring), config);
  const auto rir = model.rir({1, 1, 1}, {5, 4, 2});
  double sum = 0, sum_abs = 0;
  for (float v : rir) sum += v, sum_abs += std::fabs(v);
  EXPECT_LT(std::fabs(sum), 1e-3 * sum_abs);
}

TEST(ImageSource, SameInputGivesBitIdenticalRirs) {
  const auto room = ShoeboxRoom::from_t60(kRoomSize, 0.4, T60Formula::kEyring);
  const ImageSourceModel a(room, RirConfig{}), b(room, RirConfig{});
  const auto x = a.rir({1.2, 3.3, 1.1}, {4.1, 2.2, 1.6}), y = a.rir({1.2, 3.3, 1.1}, {4.1, 2.2, 1.6}),
             z = b.rir({1.2, 3.3, 1.1}, {4.1, 2.2, 1.6});
  EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(x.data(), z.data(), x.size() * sizeof(float)), 0);
}

TEST(ImageSource, RejectsPositionsOutsideTheRoom) {
  const ImageSourceModel model(ShoeboxRoom::from_t60(kRoomSize, 0.4, T60Formula::kEyring), RirConfig{});
  EXPECT_THROW(model.rir({6.5, 1, 1}, {1, 1, 1}), std::invalid_argument);
  EXPECT_THROW(model.rir({1, 1, 1}, {1, 1, 1}), std::invalid_argument);
}

TEST(Schroeder, AnExponentialDecayGivesItsT60) {
  // h[n] = 10^(−3n / (fs·T)) loses 60 dB of energy in T seconds: its EDC is a straight line.
  for (double t60 : {0.2, 0.5, 1.0}) {
    std::vector<float> h(static_cast<std::size_t>(2 * t60 * kRate));
    for (std::size_t i = 0; i < h.size(); ++i) h[i] = static_cast<float>(std::pow(10.0, -3.0 * i / (kRate * t60)) * (i % 2 ? 1 : -1));
    const auto t20 = fit_decay(h, kRate, -5, -25), t30 = fit_decay(h, kRate, -5, -35);
    EXPECT_NEAR(t20.t60, t60, 1e-3 * t60);
    EXPECT_NEAR(t30.t60, t60, 1e-3 * t60);
    EXPECT_LT(t20.correlation, -0.9999);
    EXPECT_NEAR(t20.begin_s, 5.0 / 60 * t60, 2.0 / kRate);
  }
  EXPECT_THROW(fit_decay(std::vector<float>(100, 0.0f), kRate), std::invalid_argument);
  EXPECT_THROW(fit_decay(std::vector<float>(100, 1.0f), kRate), std::invalid_argument);  // never decays 25 dB
}

TEST(ImageSource, ImageLatticeT60IsWhatSchroederMeasures) {
  // The validation at one T60 (test_acoustics_accuracy sweeps 0.2–0.8 s): 6×5×3 m, T20.
  RirConfig config;
  config.length = static_cast<std::size_t>(1.2 * 0.4 * kRate);
  const ImageSourceModel model(ShoeboxRoom::from_t60(kRoomSize, 0.4, T60Formula::kImageLattice), config);
  const auto fit = fit_decay(model.rir({1.3, 3.6, 1.7}, {4.2, 1.8, 1.2}), kRate, -5, -25);
  EXPECT_NEAR(fit.t60, 0.4, 0.04);
}

}  // namespace
}  // namespace percept::acoustics
