#include "period_truth.hpp"

#include <algorithm>

namespace percept::fusion {

namespace {

std::optional<double> median(std::vector<double> v, std::size_t rows) {
  if (v.empty() || 2 * v.size() < rows) return std::nullopt;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

}  // namespace

PeriodTruth period_truth(const std::vector<TruthRow>& rows) {
  PeriodTruth t;
  t.rows = static_cast<int>(rows.size());
  std::vector<double> head, body, pan;
  std::size_t speaking = 0, in_view = 0;
  for (const TruthRow& r : rows) {
    if (r.speaker_azimuth_head_deg) head.push_back(*r.speaker_azimuth_head_deg);
    if (r.speaker_azimuth_body_deg) body.push_back(*r.speaker_azimuth_body_deg);
    if (r.head_pan_deg) pan.push_back(*r.head_pan_deg);
    speaking += r.speaking.value_or(false) ? 1 : 0;
    in_view += r.in_view.value_or(false) ? 1 : 0;
  }
  t.azimuth_head_deg = median(head, rows.size());
  t.azimuth_body_deg = median(body, rows.size());
  t.speaking = !rows.empty() && 2 * speaking >= rows.size();
  t.in_view = !rows.empty() && 2 * in_view >= rows.size();
  if (!pan.empty()) t.pan_change_deg = *std::max_element(pan.begin(), pan.end()) - *std::min_element(pan.begin(), pan.end());
  return t;
}

}  // namespace percept::fusion
