// The trained likelihood tables of the Bayesian fusion rules (algorithms.md §A5–A6): P(A|S) and
// P(V|S), one row per true bin k holding the mean normalized histogram the modality produced while
// the speaker stood in bin k, over the bins of `edges_deg`, with their provenance. The YAML layout:
//
//   format: percept-likelihood-tables/1
//   provenance: {dataset: data/speaker, revision: 99f1e87, pipeline: ..., parameters: {...}}
//   edges_deg: [0, 10, ..., 180]
//   audio:  {samples: [n_0, ..., n_17], rows: [[p(A_0|S_0), ..., p(A_17|S_0)], ...]}
//   vision: {samples: [...], rows: [...]}
//
// `samples` counts the histograms behind each row (0: the bin was never trained, its row is zeros).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace percept::fusion {

using Matrix = std::vector<std::vector<double>>;  // [row][column]

struct LikelihoodTable {
  Matrix rows;                        // rows[k][i] = p(E_i | S_k)
  std::vector<std::int64_t> samples;  // histograms behind row k
};

struct LikelihoodTables {
  std::vector<double> edges_deg;
  LikelihoodTable audio, vision;
  std::map<std::string, std::string> provenance;  // dataset, revision, pipeline, ... (no date)
  std::map<std::string, std::string> parameters;  // the trainer's parameters
  int bins() const { return static_cast<int>(edges_deg.size()) - 1; }
};

// Reads and checks a table file; throws std::runtime_error with every problem as
// `file:line:column: error: ...` (wrong shape, negative or non-finite entries, bad edges).
LikelihoodTables load_likelihood_tables(const std::filesystem::path& path);

// The YAML text of `tables` (what load_likelihood_tables reads back, values to 17 significant digits).
std::string format_likelihood_tables(const LikelihoodTables& tables);

}  // namespace percept::fusion
