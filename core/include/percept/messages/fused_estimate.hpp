// The output of every fusion rule (plugins/fusion, algorithms.md §A5): the posterior over the azimuth
// bins, the estimate at its maximum (bin centre plus a sub-bin refinement), a confidence, which
// evidence was used, in the head frame, and the body frame when the head pan is known
// (conventions.md: body = head + pan, wrapped to (−180°, 180°]). A second without any evidence carries
// evidence "none", an empty posterior (has_evidence false) and no azimuth (NaN, an empty CSV cell).
#pragma once

#include <cmath>
#include <optional>
#include <string>

#include "percept/angles.hpp"
#include "percept/message_type.hpp"
#include "percept/messages/angle_histogram.hpp"

namespace percept {

struct FusedEstimate {
  AngleHistogram posterior;                // p(S) over the bins; has_evidence false when evidence is "none"
  double azimuth_head_deg = NAN;           // bin centre + sub-bin refinement; NaN without evidence
  int bin = -1;                            // the bin of the maximum; -1 without evidence
  double confidence = 0.0;                 // 0..1: the posterior mass of that bin
  std::string evidence = "none";           // audio, vision, both, none
  std::optional<double> head_pan_deg;      // the pan the evidence was measured at
  std::optional<double> azimuth_body_deg;  // head azimuth + pan, wrapped to (−180°, 180°]

  bool has_estimate() const { return bin >= 0 && std::isfinite(azimuth_head_deg); }
  void set_head_pan(double pan_deg) {
    head_pan_deg = pan_deg;
    if (!has_estimate()) return;
    azimuth_body_deg = wrap_deg(azimuth_head_deg + pan_deg);
  }

  // The columns of estimates.csv (conventions.md "Run folders"), then the bin, the pan and p(S).
  void describe(FieldWriter& w) const {
    w.begin_record();
    w.field("azimuth_head_deg", azimuth_head_deg);
    w.field("azimuth_body_deg", azimuth_body_deg.value_or(NAN));
    w.field("confidence", confidence);
    w.field("evidence", evidence);
    w.field("bin", bin);
    w.field("head_pan_deg", head_pan_deg.value_or(NAN));
    w.field("posterior", std::span<const double>(posterior.probability));
  }
};

}  // namespace percept

PERCEPT_MESSAGE_TYPE(percept::FusedEstimate, "FusedEstimate",
                     "a fusion rule's posterior over azimuth bins, estimate (head and body frame), confidence and evidence used");
