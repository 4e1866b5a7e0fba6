// The T60 validation: Schroeder integration of generated RIRs (6×5×3 m room) against the target
// T60, for T60 ∈ {0.2, 0.4, 0.6, 0.8} s and three source–microphone placements. Slow (seconds): labelled
// `accuracy`.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "acoustics/image_source.hpp"
#include "acoustics/room.hpp"
#include "acoustics/schroeder.hpp"

namespace percept::acoustics {
namespace {

constexpr int kRate = 16000;
const Vec3 kRoomSize{6, 5, 3};
const std::pair<Vec3, Vec3> kPlacements[] = {
    {{1.3, 3.6, 1.7}, {4.2, 1.8, 1.2}}, {{5.1, 4.2, 1.2}, {2.9, 2.4, 1.5}}, {{0.8, 0.9, 2.1}, {3.0, 2.5, 1.2}}};

struct Measured {
  double t20, t30;
};

std::vector<Measured> measure(const ShoeboxRoom& room, double t60) {
  RirConfig config;
  config.sample_rate = kRate;
  config.length = static_cast<std::size_t>(1.3 * t60 * kRate);
  const ImageSourceModel model(room, config);
  std::vector<Measured> out;
  for (const auto& [source, mic] : kPlacements) {
    const auto rir = model.rir(source, mic);
    out.push_back({fit_decay(rir, kRate, -5, -25).t60, fit_decay(rir, kRate, -5, -35).t60});
  }
  return out;
}

const char* name(T60Formula f) { return f == T60Formula::kSabine ? "Sabine" : f == T60Formula::kEyring ? "Eyring" : "ImageLattice"; }

// The T60 the issue validates is T20 (−5 to −25 dB), the stretch kImageLattice is fitted to.
TEST(T60, ImageLatticeRoomsMeasureWithinTenPercentOfTheTarget) {
  for (double t60 : {0.2, 0.4, 0.6, 0.8}) {
    const auto room = ShoeboxRoom::from_t60(kRoomSize, t60, T60Formula::kImageLattice);
    for (const Measured& m : measure(room, t60)) {
      std::printf("ImageLattice target %.1f s (α = %.3f): T20 %.3f s (%+.1f%%), T30 %.3f s (%+.1f%%)\n", t60, room.absorption(kFloor),
                  m.t20, 100 * (m.t20 / t60 - 1), m.t30, 100 * (m.t30 / t60 - 1));
      EXPECT_NEAR(m.t20, t60, 0.10 * t60) << "T20, target " << t60;
      // The lattice decay curves (room.hpp): its later stretch is slower, by up to +10% at 0.2 s.
      EXPECT_NEAR(m.t30, t60, 0.15 * t60) << "T30, target " << t60;
    }
  }
}

TEST(T60, TheLatticeModelPredictsTheDecayOfSabineAndEyringRooms) {
  // The diffuse-field inversions miss the target (room.hpp), by as much as the lattice model says.
  for (T60Formula formula : {T60Formula::kSabine, T60Formula::kEyring}) {
    for (double t60 : {0.2, 0.4, 0.6, 0.8}) {
      const auto room = ShoeboxRoom::from_t60(kRoomSize, t60, formula);
      const double predicted = room.predicted_t60(T60Formula::kImageLattice);
      for (const Measured& m : measure(room, t60)) {
        std::printf("%-6s target %.1f s: T20 %.3f s (%+.1f%%), T30 %.3f s (%+.1f%%); lattice model %.3f s\n", name(formula), t60, m.t20,
                    100 * (m.t20 / t60 - 1), m.t30, 100 * (m.t30 / t60 - 1), predicted);
        EXPECT_NEAR(m.t20, predicted, 0.05 * predicted) << name(formula) << " " << t60;
        if (formula == T60Formula::kEyring) {
          EXPECT_GT(m.t20, 1.1 * t60) << "Eyring rooms decay slower than Eyring predicts";
        }
      }
    }
  }
}

}  // namespace
}  // namespace percept::acoustics
