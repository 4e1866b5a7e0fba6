// The thin layer between `alsa_source` and ALSA: open, read, recover and close a capture PCM. The
// node sees only this interface, so tests replace it with a scripted device that overruns or
// vanishes on cue (an emulated ALSA PCM can do neither; platform-facts.md, "ALSA without hardware"),
// while the real implementation is tested through an ALSA `type file` PCM.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace percept::audio {

enum class SampleFormat { kS16, kS32, kFloat };

struct PcmConfig {
  std::string device = "default";  // ALSA PCM name ("default", "hw:1,0", a name defined in config_file)
  std::string config_file;         // an ALSA configuration to open the device from; empty: the system's
  int rate = 16000;
  int channels = 2;
  SampleFormat format = SampleFormat::kS16;
  int period_frames = 512;  // frames per read
  int periods = 4;          // device buffer = periods × period_frames
};

class PcmCapture {
 public:
  virtual ~PcmCapture() = default;  // closes the device
  // Reads up to `frames` frames (never more than one period) as interleaved floats in [−1, 1).
  // Returns the number of frames read, or a negative errno: −EPIPE overrun, −ESTRPIPE suspended,
  // −ENODEV (and −ENXIO, −EBADFD, −ESHUTDOWN, −EIO) the device is gone.
  virtual long read(float* interleaved, long frames) = 0;
  // After read() returned `error`, makes the device capture again (snd_pcm_recover: prepare or resume).
  // Returns 0 or a negative errno; `lost_frames` is set to the device's estimate of the frames it
  // captured but could not deliver (0 when it cannot tell).
  virtual int recover(int error, std::int64_t& lost_frames) = 0;
  // The parameters the device actually runs with, for the log.
  virtual std::string describe() const = 0;
};

// Opens a capture device; throws std::runtime_error naming the device and ALSA's reason.
using PcmOpener = std::function<std::unique_ptr<PcmCapture>(const PcmConfig&)>;
std::unique_ptr<PcmCapture> open_alsa_capture(const PcmConfig& config);

}  // namespace percept::audio
