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
//
// StreamingRender evaluates the same anchors lazily, for microphones whose placement is only known
// as the output advances (a head that turns while it listens, in a closed loop): each anchor is
// rendered with the placement given when the output first needs it.
#pragma once

#include <functional>
#include <memory>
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

class StreamingRender;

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
  friend class StreamingRender;
  struct Part {
    ImageSourceModel model;
    std::size_t hop;
  };
  class PartState;
  void render_part(const Part& part, std::span<const float> signal, const PlacementAt& placement, std::vector<std::vector<float>>& out,
                   RenderStats& stats) const;

  std::vector<Part> parts_;
  std::size_t rir_length_ = 0;
  dsp::FftBackend backend_;
};

// One signal rendered incrementally: render_until(n, placement) makes output samples [0, n) final,
// rendering every anchor they need that is not rendered yet with `placement` at the anchor's time
// (so a placement function acts from the first anchor after the previous call on; the early part's anchors lie at most one
// `block` ahead of n, the late part's one `block · late_every`). With the same placement throughout
// it renders what MovingSourceRenderer::render renders, up to float rounding (the parts are summed in
// another order). Keeps `renderer` by reference: it must outlive this object.
class StreamingRender {
 public:
  StreamingRender(const MovingSourceRenderer& renderer, std::vector<float> signal, std::size_t microphones);
  ~StreamingRender();
  StreamingRender(StreamingRender&&) noexcept;
  StreamingRender& operator=(StreamingRender&&) noexcept;

  void render_until(std::size_t n, const PlacementAt& placement);
  // Sample i of microphone m; final for i < the largest n asked so far.
  float sample(std::size_t m, std::size_t i) const;
  std::size_t size() const { return signal_.size(); }

 private:
  std::vector<float> signal_;
  std::vector<std::unique_ptr<MovingSourceRenderer::PartState>> parts_;
  std::vector<std::vector<std::vector<float>>> out_;  // per part, per microphone
  std::vector<std::size_t> next_anchor_;              // per part
};

}  // namespace percept::acoustics
