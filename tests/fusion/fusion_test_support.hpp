// Helpers shared by the fusion tests: hand-made histograms and likelihood-table files.
#pragma once

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "percept/harness.hpp"
#include "pipeline_runner.hpp"

namespace percept::testing {

// A histogram over `edges` (default 18 bins of 10°) with these values; `mask` is a string of 0/1
// per bin (empty: every bin observed). The values are used as given (not renormalized).
inline AngleHistogram histogram(const std::vector<double>& p, const std::string& mask = "", double lo = 0, double hi = 180) {
  AngleHistogram h = AngleHistogram::uniform(static_cast<int>(p.size()), lo, hi);
  h.probability = p;
  for (std::size_t i = 0; i < mask.size() && i < p.size(); ++i) h.observed[i] = mask[i] == '1';
  h.has_evidence = true;
  return h;
}

// All mass in one of 18 bins.
inline AngleHistogram one_hot(int bin, int bins = 18) {
  std::vector<double> p(static_cast<std::size_t>(bins), 0.0);
  p[static_cast<std::size_t>(bin)] = 1.0;
  return histogram(p);
}

inline AngleHistogram no_evidence(int bins = 18) { return AngleHistogram::uniform(bins); }

inline std::string yaml_list(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fmt::format("{}", v[i]);
  return s + "]";
}

// A table file with these rows (and edges) for both modalities unless `vision` is given.
inline std::filesystem::path write_tables(const std::filesystem::path& dir, const std::vector<std::vector<double>>& audio,
                                          std::vector<std::vector<double>> vision = {}, std::vector<double> edges = {}) {
  if (vision.empty()) vision = audio;
  if (edges.empty())
    for (std::size_t i = 0; i <= audio.size(); ++i) edges.push_back(180.0 * static_cast<double>(i) / static_cast<double>(audio.size()));
  std::string y = "format: percept-likelihood-tables/1\nprovenance: {dataset: hand-made}\nedges_deg: " + yaml_list(edges) + "\n";
  for (const auto* rows : {&audio, static_cast<const std::vector<std::vector<double>>*>(&vision)}) {
    y += std::string(rows == &audio ? "audio" : "vision") + ":\n  rows:\n";
    for (const auto& r : *rows) y += "    - " + yaml_list(r) + "\n";
  }
  const auto file = dir / "tables.yaml";
  std::ofstream(file) << y;
  return file;
}

inline std::vector<std::vector<double>> identity(int n) {
  std::vector<std::vector<double>> m(static_cast<std::size_t>(n), std::vector<double>(static_cast<std::size_t>(n), 0.0));
  for (int i = 0; i < n; ++i) m[static_cast<std::size_t>(i)][static_cast<std::size_t>(i)] = 1.0;
  return m;
}

// Runs one fusion node over (audio, vision) pairs stamped at 1, 2, ... s.
inline std::vector<FusedEstimate> fuse(const std::string& type, const std::map<std::string, std::string>& params,
                                       const std::vector<std::pair<AngleHistogram, AngleHistogram>>& seconds) {
  NodeHarness h(type, params);
  for (std::size_t i = 0; i < seconds.size(); ++i) {
    const Timestamp t = static_cast<Timestamp>(i + 1) * kNanosPerSecond;
    h.feed("audio", t, seconds[i].first);
    h.feed("vision", t, seconds[i].second);
  }
  h.run();
  return h.values<FusedEstimate>("estimate");
}

}  // namespace percept::testing
