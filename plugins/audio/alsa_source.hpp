// Live capture through ALSA as frames of `window` samples every `hop`, stamped at their first sample
// from the count of samples since capture started (conventions.md: never wall time).
//
// Overruns. When the program reads too slowly the device overruns (−EPIPE): the source counts it,
// logs it, recovers (snd_pcm_recover), emits an `overrun` event, drops the window in progress (no
// frame straddles the gap) and advances the sample count by the device's estimate of the samples
// lost, so timestamps stay on the device's clock. A device that disappears (unplugged: −ENODEV and
// kin) or cannot recover ends the run with an error naming the device and the sample it stopped at;
// every node is closed as usual, so what was written downstream stays valid.
//
// Ending. A device never ends by itself: `duration` stops the source after that much audio (the only
// way to end a capture from an ALSA `type file` PCM, which returns silence after its file), else it
// runs until the run is stopped.
#pragma once

#include <memory>
#include <vector>

#include "pcm_capture.hpp"
#include "percept/node.hpp"

namespace percept::audio {

class AlsaSource final : public Node {
 public:
  static constexpr Output<AudioFrame> kFrames{"frames", "windows of `window` samples every `hop` samples"};
  static constexpr Output<Event> kEvents{"events", "an `overrun` event at each gap, stamped at the first sample after it"};
  static NodeContract contract();

  AlsaSource();                           // the real ALSA device
  explicit AlsaSource(PcmOpener opener);  // another implementation of the thin layer (tests)

  void open(Context& ctx) override;
  void process(Context& ctx) override;
  void close(Context& ctx) override;

 private:
  void read_period(Context& ctx);
  Timestamp stamp(std::int64_t sample) const;

  PcmOpener opener_;
  std::unique_ptr<PcmCapture> pcm_;
  PcmConfig config_;
  int window_ = 1024, hop_ = 512;
  std::int64_t limit_ = 0;       // samples to capture; 0: no limit
  std::int64_t captured_ = 0;    // index of the next sample the device will deliver (lost ones counted)
  std::int64_t next_first_ = 0;  // first sample of the next frame
  std::int64_t skip_ = 0;        // samples still to discard before next_first_ (hop > window)
  std::vector<float> buffer_;    // interleaved samples from next_first_ to captured_
  std::vector<float> period_;    // one read
  std::int64_t overruns_ = 0, lost_ = 0;
  Timestamp last_event_ = kTimestampMin;
};

}  // namespace percept::audio
