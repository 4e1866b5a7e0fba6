// A probability vector over azimuth bins with explicit edges, a per-bin `observed` mask and an
// explicit "no evidence" state (conventions.md, "Angle histograms"): absence is never a flat vector.
#pragma once

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "percept/message_type.hpp"

namespace percept {

struct AngleHistogram {
  std::vector<double> edges_deg;       // bins + 1 increasing edges
  std::vector<double> probability;     // sums to 1 over observed bins when has_evidence
  std::vector<std::uint8_t> observed;  // 1 where this modality could have seen the bin
  bool has_evidence = false;

  // `bins` equal bins over [lo, hi]; bin i covers [edge_i, edge_{i+1}), the last one closed at hi.
  static AngleHistogram uniform(int bins = 18, double lo_deg = 0.0, double hi_deg = 180.0) {
    AngleHistogram h;
    h.edges_deg.resize(static_cast<std::size_t>(bins) + 1);
    for (int i = 0; i <= bins; ++i) h.edges_deg[static_cast<std::size_t>(i)] = lo_deg + (hi_deg - lo_deg) * i / bins;
    h.probability.assign(static_cast<std::size_t>(bins), 0.0);
    h.observed.assign(static_cast<std::size_t>(bins), 1);
    return h;
  }

  int bins() const { return static_cast<int>(probability.size()); }
  double centre_deg(int bin) const {
    return 0.5 * (edges_deg[static_cast<std::size_t>(bin)] + edges_deg[static_cast<std::size_t>(bin) + 1]);
  }
  // The bin holding `deg`, or -1 outside [first edge, last edge].
  int bin_of(double deg) const {
    if (edges_deg.empty() || deg < edges_deg.front() || deg > edges_deg.back()) return -1;
    auto it = std::upper_bound(edges_deg.begin(), edges_deg.end(), deg);
    int bin = static_cast<int>(it - edges_deg.begin()) - 1;
    return std::min(bin, bins() - 1);
  }

  void describe(FieldWriter& w) const {
    w.begin_record();
    w.field("bin", std::span<const double>(probability));
    std::string mask;
    for (auto o : observed) mask.push_back(o ? '1' : '0');
    w.field("observed_mask", mask);
    w.field("has_evidence", has_evidence);
  }
};

}  // namespace percept

PERCEPT_MESSAGE_TYPE(percept::AngleHistogram, "AngleHistogram",
                     "probability over azimuth bins with edges, observed mask and a no-evidence state");
