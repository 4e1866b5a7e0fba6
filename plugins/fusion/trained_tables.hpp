// The likelihood tables of a trained rule (bayes_av, product_av, bayes_filter) with the smoothing
// they are used with: the `tables` and `smoothing` parameters, loading in open(), and each
// modality's soft posterior q(S) (soft_posterior.hpp), after checking that the histogram's bins are
// the bins the tables were trained on.
#pragma once

#include <vector>

#include "evidence.hpp"
#include "likelihood_tables.hpp"
#include "percept/node.hpp"

namespace percept::fusion {

class TrainedTables {
 public:
  // Adds `tables` and `smoothing` to a rule's contract.
  static NodeContract& declare(NodeContract& c);
  void open(Context& ctx);

  std::vector<double> audio_posterior(const Evidence& e, const std::vector<double>& edges) const;
  std::vector<double> vision_posterior(const Evidence& e, const std::vector<double>& edges) const;

 private:
  LikelihoodTables tables_;
  double smoothing_ = 0.0;
  std::string path_;
};

}  // namespace percept::fusion
