#include "eval_report.hpp"

#include <fmt/format.h>

#include <cmath>

#include "csv_cells.hpp"
#include "eval_plots.hpp"
#include "percept/text_quoting.hpp"

namespace percept::cli {

std::string fixed(double v, int digits) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : "-"; }
std::string percent(double v) { return std::isfinite(v) ? fmt::format("{:.1f}%", 100 * v) : "-"; }

std::string metrics_csv_header() {
  return "condition,periods,estimated,mae_deg,accuracy_10deg,bin_accuracy,one_bin_accuracy,estimated_fraction,false_estimates\n";
}

std::string metrics_csv_row(const std::string& label, const Metrics& m) {
  auto num = [](double v) { return std::isfinite(v) ? fmt::format("{:.6f}", v) : std::string(); };
  return fmt::format("{},{},{},{},{},{},{},{},{}\n", csv_quote(label), m.periods, m.estimated, num(m.mae_deg()), num(m.accuracy_10()),
                     num(m.bin_accuracy()), num(m.one_bin_accuracy()), num(m.estimated_fraction()), m.false_estimates);
}

std::string metrics_markdown(const std::vector<std::pair<std::string, Metrics>>& rows) {
  std::string md =
      "| condition | seconds | MAE (deg) | within ±10° | bin accuracy | within one bin | with an estimate | estimates without a speaker |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& [label, m] : rows)
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", markdown_cell(label), m.periods, fixed(m.mae_deg()),
                      percent(m.accuracy_10()), percent(m.bin_accuracy()), percent(m.one_bin_accuracy()), percent(m.estimated_fraction()),
                      m.false_estimates);
  return md;
}

std::string periods_csv(const std::vector<ScoredPeriod>& periods) {
  auto opt = [](const std::optional<double>& v) { return v ? fmt::format("{:.4f}", *v) : std::string(); };
  std::string csv = "t,present,truth_deg,estimate_deg,error_deg,truth_bin,estimate_bin\n";
  for (const auto& p : periods) {
    const double e = p.error_deg();
    csv += fmt::format("{},{},{},{},{},{},{}\n", format_seconds(p.end), p.present ? 1 : 0, opt(p.truth_deg), opt(p.estimate_deg),
                       std::isfinite(e) ? fmt::format("{:.4f}", e) : "", p.truth_bin, p.estimate_bin);
  }
  return csv;
}

cv::Mat error_over_time_plot(const std::vector<ScoredPeriod>& periods, const std::string& title) {
  Series err{"|error| (speaker present)", {}, {}, palette(3), true};
  double peak = 10;
  for (const auto& p : periods) {
    err.x.push_back(ns_to_seconds(p.end));
    const double e = p.present ? p.error_deg() : NAN;
    err.y.push_back(e);
    if (std::isfinite(e)) peak = std::max(peak, e);
  }
  Series limit{"10 deg", {}, {}, palette(7), false};
  if (!periods.empty()) {
    limit.x = {ns_to_seconds(periods.front().end), ns_to_seconds(periods.back().end)};
    limit.y = {10.0, 10.0};
  }
  return line_plot(PlotSpec{title, "t (s)", "error (deg)", 0, std::ceil(peak / 10) * 10, {limit, err}});
}

cv::Mat estimate_vs_truth_plot(const std::vector<ScoredPeriod>& periods, const std::string& title) {
  Series truth{"truth", {}, {}, palette(2), false}, est{"estimate", {}, {}, palette(0), true};
  for (const auto& p : periods) {
    const double t = ns_to_seconds(p.end);
    truth.x.push_back(t);
    truth.y.push_back(p.present && p.truth_deg ? *p.truth_deg : NAN);
    est.x.push_back(t);
    est.y.push_back(p.estimate_deg ? *p.estimate_deg : NAN);
  }
  return line_plot(PlotSpec{title, "t (s)", "azimuth, head frame (deg)", 0, 180, {truth, est}});
}

}  // namespace percept::cli
