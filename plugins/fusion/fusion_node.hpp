// What every fusion rule shares (algorithms.md §A5; conventions.md "Angle histograms", "Time"): the
// ports, the matching of the audio and visual histograms of one period (exact timestamps), the voice
// gate, the head pan and the FusedEstimate. A rule only says how it turns the evidence of one period
// into a posterior over the bins:
//
//   class AudioOnly final : public FusionNode {
//    public:
//     static NodeContract contract() { return fusion_contract("audio_only", "..."); }
//    protected:
//     std::vector<double> fuse(const FusionInput& in) override { return in.audio ? in.audio->p : {}; }
//   };
//
// Per input set the node (1) takes the pan, (2) when a histogram is there, decides which evidence
// the period has and emits one FusedEstimate stamped at the histograms' time, then (3) counts the
// set's voice flag into the next period. Vision is used alone when the voice gate (if connected)
// flagged fewer than `min_voice_fraction` of the period's windows; each modality drops out when its
// histogram says "no evidence" or is missing at that stamp. With `audio_hold` the last audio
// evidence stands in for that many silent periods after it. Different bin edges on the two
// histograms (or against a rule's tables) stop the run with both edge lists, and so do histograms
// of different periods (which would pair up only at some stamps).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "evidence.hpp"
#include "percept/node.hpp"

namespace percept::fusion {

struct FusionInput {
  Timestamp t = 0;
  const Evidence* audio = nullptr;   // nullptr: no audio evidence this period (or no voice)
  const Evidence* vision = nullptr;  // nullptr: no visual evidence this period
  const std::vector<double>* edges = nullptr;
};

class FusionNode : public Node {
 public:
  static constexpr Input<AngleHistogram> kAudio{"audio", "p(A): the audio histogram of each period, stamped at its end"};
  static constexpr Input<AngleHistogram> kVision{"vision", "p(V): the visual histogram of the same period (the same stamp)"};
  static constexpr Input<Flag> kVoice{"voice", "the voice gate per audio window; unconnected: the audio histogram's evidence decides"};
  static constexpr Input<HeadCommand> kPan{"pan", "the head's current pan (pan_deg); unconnected: no body-frame azimuth"};
  static constexpr Output<FusedEstimate> kEstimate{"estimate", "one estimate per period: posterior, azimuth, confidence, evidence"};

  // The ports and the shared parameters; a rule adds its own.
  static NodeContract fusion_contract(std::string type, std::string doc);

  void open(Context& ctx) final;
  void process(Context& ctx) final;

 protected:
  virtual void configure(Context&) {}
  // For the single-modality baselines: that modality never counts as evidence.
  void ignore_audio() { use_audio_ = false; }
  void ignore_vision() { use_vision_ = false; }
  // The posterior of one period (normalized by the caller), called when at least one modality has
  // evidence; an empty vector means "no estimate". Throw std::invalid_argument for bad input.
  virtual std::vector<double> fuse(const FusionInput& in) = 0;

 private:
  bool use_audio_ = true, use_vision_ = true;
  double min_voice_fraction_ = 0.0;
  int audio_hold_ = 0, periods_since_audio_ = 0;
  std::optional<Evidence> last_audio_;
  std::int64_t voiced_ = 0, windows_ = 0;
  std::optional<double> pan_deg_;
  // The shortest time between two histograms of one input: its period, once a few have come.
  struct Spacing {
    std::optional<Timestamp> last;
    Timestamp shortest = kTimestampMax;
    int seen = 0;
    void add(Timestamp t);
  };
  Spacing audio_spacing_, vision_spacing_;
};

}  // namespace percept::fusion
