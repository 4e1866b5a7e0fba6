// What `percept eval` writes about one run, and the pieces `percept compare` reuses: the metrics as
// CSV and Markdown rows, the per-period CSV, and the two plots (error over time; estimate vs truth).
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "eval_metrics.hpp"

namespace percept::cli {

std::string metrics_csv_header();  // condition,periods,estimated,... (one line, with newline)
std::string metrics_csv_row(const std::string& label, const Metrics& m);
std::string metrics_markdown(const std::vector<std::pair<std::string, Metrics>>& rows);
std::string periods_csv(const std::vector<ScoredPeriod>& periods);

cv::Mat error_over_time_plot(const std::vector<ScoredPeriod>& periods, const std::string& title);
cv::Mat estimate_vs_truth_plot(const std::vector<ScoredPeriod>& periods, const std::string& title);

// "12.3" or "-" for NaN; percentages as "87.5%".
std::string fixed(double v, int digits = 1);
std::string percent(double v);

}  // namespace percept::cli
