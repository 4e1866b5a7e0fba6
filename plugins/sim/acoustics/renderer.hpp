// Renders a mono source signal along a trajectory to M microphones through a shoebox room.
//
// Block-wise RIR updates with cross-fading: every `hop` samples (an anchor) the RIRs are recomputed
// for the placement at that time, and the anchor's convolution covers the hop before and the hop after
// it, weighted by cos²(π/2·(n − anchor)/hop). Consecutive weights sum to 1, so a static source renders
// exactly its convolution with the RIR, and a moving one glides from filter to filter without clicks:
// every output sample is a smooth blend of two time-invariant convolutions.
//
// The RIR is split by reflection order: the direct path and the early reflections (order ≤
// early_max_order, a few dozen images) are updated every `block` samples, because they carry the
// direction and the delay a localizer measures; the late reflections (up to ~10⁵ images, a diffuse
// tail whose fine structure no listener tracks) every `late_every` blocks. Both parts are convolved
// by FFT (overlap-save) per anchor.
//
// Placements are taken at the reception time of each anchor. The retarded-time correction (the source
// moved v·d/c while the sound travelled, a few millimetres at walking speed) is not modelled.
#pragma once

#include <functional>
#include <span>
#include <vector>

#include "acoustics/image_source.hpp"
#include "acoustics/room.hpp"
#include "percept/dsp/fft.hpp"

namespace percept::acoustics {

struct RendererConfig {
  int block = 256;          // samples between updates of the direct path and the early reflections
  int late_every = 16;      // the late reflections are updated every this many blocks
  int early_max_order = 2;  // orders 0 … this are "early"; −1 updates the whole RIR every block
};

// Where the source and the microphones are at time t (s). The microphone count must not change.
struct Placement {
  Vec3 source;
  std::vector<Vec3> mics;
};
using PlacementAt = std::function<Placement(double t)>;

// A piecewise-linear path through timed points, held before the first and after the last.
class Trajectory {
 public:
  // times strictly increasing, one point per time, at least one point.
  Trajectory(std::vector<double> times, std::vector<Vec3> points);
  static Trajectory fixed(const Vec3& point) { return Trajectory({0.0}, {point}); }
  Vec3 at(double t) const;

 private:
  std::vector<double> times_;
  std::vector<Vec3> points_;
};

struct RenderStats {
  std::size_t anchors = 0;  // over all parts
  std::size_t rirs = 0;     // RIRs computed, over all parts and microphones (unchanged placements reuse theirs)
};

class MovingSourceRenderer {
 public:
  MovingSourceRenderer(const ShoeboxRoom& room, const RirConfig& rir, const RendererConfig& config = {},
                       dsp::FftBackend backend = dsp::FftBackend::kDefault);

  // One signal per microphone, signal.size() samples each (the reverberation after the end is cut:
  // pad the signal for it). Thread-safe: every call plans its own FFTs.
  std::vector<std::vector<float>> render(std::span<const float> signal, const PlacementAt& placement, RenderStats* stats = nullptr) const;
  std::vector<std::vector<float>> render(std::span<const float> signal, const Trajectory& source, std::span<const Vec3> mics,
                                         RenderStats* stats = nullptr) const;

  // The length of the full RIR, samples.
  std::size_t rir_length() const { return rir_length_; }

 private:
  struct Part {
    ImageSourceModel model;
    std::size_t hop;
  };
  void render_part(const Part& part, std::span<const float> signal, const PlacementAt& placement, std::vector<std::vector<float>>& out,
                   RenderStats& stats) const;

  std::vector<Part> parts_;
  std::size_t rir_length_ = 0;
  dsp::FftBackend backend_;
};

}  // namespace percept::acoustics
