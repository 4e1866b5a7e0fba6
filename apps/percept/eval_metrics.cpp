// property_tree includes the old boost/bind.hpp, which otherwise prints a deprecation note.
#define BOOST_BIND_GLOBAL_PLACEHOLDERS
#include "eval_metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numeric>
#include <set>
#include <stdexcept>

#include "csv_cells.hpp"
#include "percept/messages/angle_histogram.hpp"
#include "period_truth.hpp"
#include "scene/truth_csv.hpp"

namespace percept::cli {

namespace {

const AngleHistogram& head_bins() {
  static const AngleHistogram bins = AngleHistogram::uniform(18, 0.0, 180.0);
  return bins;
}

}  // namespace

std::vector<EstimateRow> read_estimates_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open the estimates file", path.string()));
  const std::string file = path.string();
  auto fail = [&](int line, int column, const std::string& what) {
    return std::runtime_error(fmt::format("{}:{}:{}: {}", file, line, column, what));
  };
  std::string line;
  if (!std::getline(in, line)) throw fail(1, 1, "the estimates file is empty; it needs a header with t, azimuth_head_deg and evidence");
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 byte-order mark, as some editors write
  const auto header = csv_cells(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col.emplace(header[i].first, i);
  for (const char* required : {"t", "azimuth_head_deg", "evidence"})
    if (!col.count(required))
      throw fail(1, 1,
                 fmt::format("the estimates file has no `{}` column (conventions.md \"Run folders\": t, azimuth_head_deg, "
                             "azimuth_body_deg, confidence, evidence)",
                             required));
  std::vector<EstimateRow> rows;
  std::optional<Timestamp> last;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const auto cells = csv_cells(line);
    if (cells.size() != header.size())
      throw fail(number, 1, fmt::format("the row has {} cells, the header {}", cells.size(), header.size()));
    const auto& t = cells[col.at("t")];
    const auto ns = scene::parse_seconds(t.first);
    if (!ns) throw fail(number, t.second, fmt::format("t must be a time in seconds, got '{}'", t.first));
    if (last && *ns < *last)
      throw fail(number, t.second, fmt::format("times must not decrease, but t = {} s follows {} s", t.first, format_seconds(*last)));
    if (last && *ns == *last) throw fail(number, t.second, fmt::format("two estimates at t = {} s: a run writes one per period", t.first));
    last = ns;
    const auto& az = cells[col.at("azimuth_head_deg")];
    const auto& evidence_cell = cells[col.at("evidence")];
    const std::string evidence = evidence_cell.first;
    if (evidence != "audio" && evidence != "vision" && evidence != "both" && evidence != "none")
      throw fail(number, evidence_cell.second,
                 fmt::format("evidence must be audio, vision, both or none, got '{}' (a row cut short?)", evidence));
    if (az.first.empty() || evidence == "none") {
      rows.push_back(EstimateRow{*ns, false, 0, std::nullopt, 0, evidence});
      continue;
    }
    auto number_of = [&](const std::pair<std::string, int>& cell, const char* what) {
      char* end = nullptr;
      const double v = std::strtod(cell.first.c_str(), &end);
      if (end == cell.first.c_str() || *end != '\0' || !std::isfinite(v))
        throw fail(number, cell.second, fmt::format("{} must be a number, got '{}'", what, cell.first));
      return v;
    };
    EstimateRow r;
    r.t = *ns;
    r.azimuth_head_deg = number_of(az, "azimuth_head_deg");
    if (r.azimuth_head_deg < 0 || r.azimuth_head_deg > 180)
      throw fail(number, az.second,
                 fmt::format("azimuth_head_deg must lie in the head frame's 0-180 deg (conventions.md), got {}", az.first));
    r.evidence = evidence;
    if (col.count("confidence") && !cells[col.at("confidence")].first.empty())
      r.confidence = number_of(cells[col.at("confidence")], "confidence");
    if (col.count("bin") && !cells[col.at("bin")].first.empty()) {
      const auto& cell = cells[col.at("bin")];
      const double bin = number_of(cell, "bin");
      if (bin != std::floor(bin) || bin < -1 || bin >= head_bins().bins())
        throw fail(number, cell.second,
                   fmt::format("bin must be a whole number from -1 to {}, got '{}'", head_bins().bins() - 1, cell.first));
      r.bin = static_cast<int>(bin);
    }
    rows.push_back(r);
  }
  return rows;
}

ScoredSeconds parse_scored_seconds(const std::string& name) {
  if (name == "present") return ScoredSeconds::kPresent;
  if (name == "in_view") return ScoredSeconds::kInView;
  if (name == "speaking") return ScoredSeconds::kSpeaking;
  throw std::invalid_argument(fmt::format("--seconds must be present, in_view or speaking, got '{}'", name));
}

std::string scored_seconds_note(ScoredSeconds scored) {
  switch (scored) {
    case ScoredSeconds::kInView:
      return "only the seconds with the speaker in view are scored (`--seconds in_view`)";
    case ScoredSeconds::kSpeaking:
      return "only the seconds with the speaker speaking are scored (`--seconds speaking`)";
    case ScoredSeconds::kPresent:
      break;
  }
  return "";
}

double ScoredPeriod::error_deg() const { return truth_deg && estimate_deg ? std::abs(*estimate_deg - *truth_deg) : NAN; }

std::vector<ScoredPeriod> score_run(const std::vector<EstimateRow>& rows, const std::filesystem::path& truth_csv, Timestamp period,
                                    ScoredSeconds scored, const std::filesystem::path& estimates_csv) {
  // A run writes a row per period, at the period's end: rows that all lie on a grid coarser than the
  // scored period (gaps of 2 s and 4 s: a 2-s run, one row missing) come from a run with a longer one,
  // and the periods between them would count as misses. Gaps of 2 s and 3 s are a 1-s run that wrote
  // rows only where it had evidence, and are scored as they are.
  if (rows.size() >= 3) {
    constexpr Timestamp kMs = kNanosPerSecond / 1000;
    std::int64_t grid_ms = 0;  // the gaps' greatest common divisor, in whole milliseconds
    for (std::size_t i = 1; i < rows.size(); ++i) grid_ms = std::gcd(grid_ms, (rows[i].t - rows[i - 1].t + kMs / 2) / kMs);
    if (const Timestamp grid = grid_ms * kMs; grid >= period + period / 2)
      throw std::runtime_error(fmt::format(
          "{}: the rows lie {} s apart or a multiple of it, but each {} s period is scored: the periods between them would count as "
          "misses; score the run with --period {}, or run the pipeline with a period of {} s",
          estimates_csv.string(), format_seconds(grid), format_seconds(period), format_seconds(grid), format_seconds(period)));
  }
  std::vector<EstimateRow> estimates;
  std::copy_if(rows.begin(), rows.end(), std::back_inserter(estimates), [](const EstimateRow& r) { return r.has_azimuth; });
  const std::vector<scene::TruthSample> truth = scene::read_truth_csv(truth_csv);
  std::vector<ScoredPeriod> out;
  if (truth.empty())
    throw std::runtime_error(fmt::format("{}: the truth has a header and no rows; there is nothing to score against", truth_csv.string()));
  const auto beyond =
      std::count_if(estimates.begin(), estimates.end(), [&](const EstimateRow& e) { return e.t > truth.back().t + period; });
  if (beyond > 0)
    fmt::print(stderr,
               "warning: {} estimate(s) come after the truth's last row (t = {} s) and are not scored: is {} this run's recording?\n",
               beyond, format_seconds(truth.back().t), truth_csv.string());
  std::size_t next_truth = 0, next_estimate = 0, shadowed = 0;
  for (Timestamp end = period; end - period <= truth.back().t; end += period) {
    std::vector<TruthRow> rows;
    while (next_truth < truth.size() && truth[next_truth].t < end) rows.push_back(truth[next_truth++].row);
    const fusion::PeriodTruth pt = fusion::period_truth(rows);
    ScoredPeriod p;
    p.end = end;
    p.truth_deg = pt.azimuth_head_deg;
    const bool counted = scored == ScoredSeconds::kInView ? pt.in_view : scored == ScoredSeconds::kSpeaking ? pt.speaking : pt.present();
    p.present = counted && pt.azimuth_head_deg.has_value();
    p.nobody = !pt.present();  // seconds with the speaker but out of the scored ones, or of unknown azimuth, are not scored
    if (p.truth_deg) p.truth_bin = head_bins().bin_of(*p.truth_deg);
    while (next_estimate < estimates.size() && estimates[next_estimate].t <= end - period) ++next_estimate;
    const EstimateRow* chosen = nullptr;
    while (next_estimate < estimates.size() && estimates[next_estimate].t <= end) {
      shadowed += chosen ? 1 : 0;
      chosen = &estimates[next_estimate++];
    }
    if (chosen) {
      p.estimate_deg = chosen->azimuth_head_deg;
      p.estimate_bin = chosen->bin.value_or(head_bins().bin_of(chosen->azimuth_head_deg));
    }
    out.push_back(p);
  }
  // Scoring only the last of several estimates per period would quietly drop the others: a run made
  // with another period than the one it is scored with is a usage error, and the fix is known.
  if (shadowed > 0) {
    // The gaps shorter than the period are what makes the clash (rows without an azimuth are gone
    // from `estimates`, which would lengthen others), and at least one exists.
    std::vector<Timestamp> gaps;
    for (std::size_t i = 1; i < estimates.size(); ++i)
      if (estimates[i].t - estimates[i - 1].t < period) gaps.push_back(estimates[i].t - estimates[i - 1].t);
    std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2), gaps.end());
    const Timestamp spacing = gaps[gaps.size() / 2];
    throw std::runtime_error(fmt::format(
        "{}: {} estimate(s) share a {} s period with a later one, and each period scores one estimate: the run's estimates are {} s "
        "apart (the median gap); score it with --period {}, or run the pipeline with a period of {} s",
        estimates_csv.string(), shadowed, format_seconds(period), format_seconds(spacing), format_seconds(spacing),
        format_seconds(period)));
  }
  return out;
}

void Metrics::add(const ScoredPeriod& p) {
  if (!p.present) {
    false_estimates += p.nobody && p.estimate_deg ? 1 : 0;
    return;
  }
  ++periods;
  if (!p.estimate_deg) return;
  ++estimated;
  const double e = p.error_deg();
  error_sum += e;
  within_10 += e <= 10.0 ? 1 : 0;
  bin_correct += p.estimate_bin == p.truth_bin && p.truth_bin >= 0 ? 1 : 0;
  within_one_bin += std::abs(p.estimate_bin - p.truth_bin) <= 1 && p.truth_bin >= 0 && p.estimate_bin >= 0 ? 1 : 0;
}

void Metrics::add(const Metrics& m) {
  periods += m.periods;
  estimated += m.estimated;
  within_10 += m.within_10;
  bin_correct += m.bin_correct;
  within_one_bin += m.within_one_bin;
  error_sum += m.error_sum;
  false_estimates += m.false_estimates;
}

double Metrics::mae_deg() const { return estimated ? error_sum / estimated : NAN; }
double Metrics::accuracy_10() const { return periods ? static_cast<double>(within_10) / periods : NAN; }
double Metrics::bin_accuracy() const { return periods ? static_cast<double>(bin_correct) / periods : NAN; }
double Metrics::one_bin_accuracy() const { return periods ? static_cast<double>(within_one_bin) / periods : NAN; }
double Metrics::estimated_fraction() const { return periods ? static_cast<double>(estimated) / periods : NAN; }

Metrics summarize(const std::vector<ScoredPeriod>& periods) {
  Metrics m;
  for (const auto& p : periods) m.add(p);
  return m;
}

std::vector<Metrics> periods_over_draws(const std::vector<const std::vector<ScoredPeriod>*>& draws) {
  std::vector<Metrics> units;
  for (std::size_t s = 0; s < draws.size(); ++s) {
    if (s == 0) units.resize(draws[s]->size());
    units.resize(std::min(units.size(), draws[s]->size()));
    for (std::size_t k = 0; k < units.size(); ++k) units[k].add((*draws[s])[k]);
  }
  return units;
}

std::vector<std::string> condition_labels(const std::filesystem::path& recording) {
  std::vector<std::string> labels{"all"};
  const std::filesystem::path file = recording / "conditions.json";
  if (!std::filesystem::exists(file)) return labels;
  boost::property_tree::ptree tree;
  try {
    boost::property_tree::read_json(file.string(), tree);
  } catch (const boost::property_tree::json_parser_error& e) {
    throw std::runtime_error(fmt::format("{}:{}: {}", file.string(), e.line(), e.message()));
  }
  const bool top_is_object = std::none_of(tree.begin(), tree.end(), [](const auto& child) { return child.first.empty(); });
  const auto c = tree.get_child_optional("conditions");
  if (top_is_object && !c) return labels;  // a scene without conditions: only "all"
  if (!top_is_object || (c->empty() && !c->data().empty()))
    throw std::runtime_error(
        fmt::format("{}: expected an object {{\"conditions\": {{\"key\": \"value\", …}}}} (conventions.md)", file.string()));
  std::set<std::string> seen;
  for (const auto& [key, value] : *c) {
    if (key.empty() || !value.empty())
      throw std::runtime_error(fmt::format("{}: every condition must be a \"key\": value pair with a single value{}", file.string(),
                                           key.empty() ? std::string() : ", but '" + key + "' holds a list or an object"));
    if (!seen.insert(key).second) throw std::runtime_error(fmt::format("{}: the condition '{}' is given twice", file.string(), key));
    if (key != "split") labels.push_back(key + "=" + value.data());  // the split is the folder
  }
  return labels;
}

}  // namespace percept::cli
