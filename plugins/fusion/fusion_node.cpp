#include "fusion_node.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "estimate.hpp"

namespace percept::fusion {

NodeContract FusionNode::fusion_contract(std::string type, std::string doc) {
  return NodeContract(std::move(type), std::move(doc))
      .optional_input(kAudio)
      .optional_input(kVision)
      .optional_input(kVoice)
      .optional_input(kPan)
      .output(kEstimate)
      .param(
          ParamSpec::real("min_voice_fraction", "share of a period's gate flags that must say voice for the audio to count (at least one)")
              .defaults_to(0.0)
              .range(0, 1))
      .param(ParamSpec::integer("audio_hold",
                                "periods after the last one with audio evidence in which that evidence stands in for a silent period "
                                "(the talker is still where they were last heard); it counts as audio evidence")
                 .defaults_to(0)
                 .range(0, 10));
}

void FusionNode::open(Context& ctx) {
  if (!ctx.connected(kAudio.name) && !ctx.connected(kVision.name))
    ctx.fail("neither `audio` nor `vision` is connected: a fusion rule needs at least one histogram stream");
  min_voice_fraction_ = ctx.param<double>("min_voice_fraction");
  audio_hold_ = ctx.param<int>("audio_hold");
  configure(ctx);
}

void FusionNode::Spacing::add(Timestamp t) {
  if (last) shortest = std::min(shortest, t - *last);
  last = t;
  ++seen;
}

void FusionNode::process(Context& ctx) {
  if (const HeadCommand* pan = ctx.get(kPan)) pan_deg_ = pan->pan_deg;
  const AngleHistogram* audio = ctx.get(kAudio);
  const AngleHistogram* vision = ctx.get(kVision);
  if (audio) audio_spacing_.add(ctx.timestamp());
  if (vision) vision_spacing_.add(ctx.timestamp());
  // Three histograms each: a skipped period (a camera gap) lengthens one spacing, not the shortest.
  if (audio_spacing_.seen >= 3 && vision_spacing_.seen >= 3 && audio_spacing_.shortest != vision_spacing_.shortest)
    ctx.fail(
        fmt::format("the audio histograms come every {} s and the visual ones every {} s: fusion pairs one of each per period, so "
                    "give the nodes that make them the same `period`",
                    format_seconds(audio_spacing_.shortest), format_seconds(vision_spacing_.shortest)));
  if (audio != nullptr || vision != nullptr) {
    try {
      if (audio && vision) require_same_edges(audio->edges_deg, "audio histogram", vision->edges_deg, "visual histogram");
      std::optional<Evidence> a = audio ? evidence_of(*audio, "audio") : std::nullopt;
      std::optional<Evidence> v = vision ? evidence_of(*vision, "visual") : std::nullopt;
      if (!use_audio_) a.reset();
      if (!use_vision_) v.reset();
      if (ctx.connected(kVoice.name)) {
        const bool voice = voiced_ > 0 && static_cast<double>(voiced_) >= min_voice_fraction_ * static_cast<double>(windows_);
        if (!voice) a.reset();
      }
      if (a) {
        last_audio_ = *a;
        periods_since_audio_ = 0;
      } else if (last_audio_ && ++periods_since_audio_ <= audio_hold_) {
        a = last_audio_;
      }
      const std::vector<double>& edges = audio ? audio->edges_deg : vision->edges_deg;
      const FusionInput in{ctx.timestamp(), a ? &*a : nullptr, v ? &*v : nullptr, &edges};
      const char* used = a && v ? "both" : a ? "audio" : v ? "vision" : "none";
      FusedEstimate e = (a || v) ? make_estimate(fuse(in), edges, used) : make_estimate({}, edges, "none");
      if (pan_deg_) e.set_head_pan(*pan_deg_);
      ctx.emit(kEstimate, ctx.timestamp(), std::move(e));
    } catch (const std::invalid_argument& e) {
      ctx.fail(fmt::format("at t = {} s: {}", format_seconds(ctx.timestamp()), e.what()));
    }
    voiced_ = windows_ = 0;
  }
  if (const Flag* voice = ctx.get(kVoice)) {
    ++windows_;
    voiced_ += voice->value ? 1 : 0;
  }
}

}  // namespace percept::fusion
