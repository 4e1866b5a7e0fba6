#include "trained_tables.hpp"

#include <filesystem>

#include "soft_posterior.hpp"

namespace percept::fusion {

NodeContract& TrainedTables::declare(NodeContract& c) {
  return c
      .param(ParamSpec::existing_file("tables", "the likelihood tables P(A|S), P(V|S) (YAML, written by likelihood_trainer)")
                 .defaults_to(std::string("config/fusion/likelihood_tables.yaml")))
      .param(ParamSpec::real("smoothing",
                             "additive smoothing α of every table entry before its row is renormalized: untrained rows become flat, "
                             "unseen bins spread their evidence evenly; 0 keeps zeros (never divides by zero)")
                 .defaults_to(0.001)
                 .at_least(0));
}

void TrainedTables::open(Context& ctx) {
  path_ = ctx.param<std::string>("tables");
  smoothing_ = ctx.param<double>("smoothing");
  if (!std::filesystem::exists(path_))
    ctx.fail("the likelihood tables '" + path_ +
             "' do not exist; train them with `percept train pipelines/speaker_localization.yaml --dataset DIR` (its `train` variant)");
  try {
    tables_ = load_likelihood_tables(path_);
  } catch (const std::exception& e) {
    ctx.fail(e.what());
  }
}

std::vector<double> TrainedTables::audio_posterior(const Evidence& e, const std::vector<double>& edges) const {
  require_same_edges(edges, "audio histogram", tables_.edges_deg, "likelihood tables (" + path_ + ")");
  return soft_posterior(tables_.audio.rows, e, smoothing_);
}

std::vector<double> TrainedTables::vision_posterior(const Evidence& e, const std::vector<double>& edges) const {
  require_same_edges(edges, "visual histogram", tables_.edges_deg, "likelihood tables (" + path_ + ")");
  return soft_posterior(tables_.vision.rows, e, smoothing_);
}

}  // namespace percept::fusion
