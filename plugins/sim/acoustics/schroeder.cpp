#include "acoustics/schroeder.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace percept::acoustics {

std::vector<double> energy_decay_curve_db(std::span<const float> rir) {
  std::vector<double> edc(rir.size());
  double tail = 0;
  for (std::size_t i = rir.size(); i-- > 0;) {
    tail += static_cast<double>(rir[i]) * rir[i];
    edc[i] = tail;
  }
  const double total = rir.empty() ? 0 : edc[0];
  if (total <= 0) throw std::invalid_argument("energy_decay_curve_db: the impulse response is silent");
  for (double& e : edc) e = e > 0 ? 10.0 * std::log10(e / total) : -std::numeric_limits<double>::infinity();
  return edc;
}

DecayFit fit_decay(std::span<const float> rir, int sample_rate, double from_db, double to_db) {
  if (!(from_db < 0 && to_db < from_db))
    throw std::invalid_argument(fmt::format("fit_decay: need 0 > from_db > to_db, got {} and {}", from_db, to_db));
  const std::vector<double> edc = energy_decay_curve_db(rir);
  std::size_t begin = 0;
  while (begin < edc.size() && edc[begin] > from_db) ++begin;
  std::size_t end = begin;
  while (end < edc.size() && edc[end] > to_db) ++end;
  if (end >= edc.size())
    throw std::invalid_argument(fmt::format("fit_decay: the decay curve does not fall to {} dB within the {} samples", to_db, rir.size()));
  if (end - begin < 2) throw std::invalid_argument("fit_decay: the decay curve drops from from_db to to_db within two samples");

  // Least squares on (t, EDC) over [begin, end), with t centred for numerical stability.
  const double count = static_cast<double>(end - begin);
  double mean_t = 0, mean_e = 0;
  for (std::size_t i = begin; i < end; ++i) {
    mean_t += static_cast<double>(i) / sample_rate;
    mean_e += edc[i];
  }
  mean_t /= count;
  mean_e /= count;
  double stt = 0, ste = 0, see = 0;
  for (std::size_t i = begin; i < end; ++i) {
    const double t = static_cast<double>(i) / sample_rate - mean_t, e = edc[i] - mean_e;
    stt += t * t;
    ste += t * e;
    see += e * e;
  }
  DecayFit fit;
  fit.slope_db_per_s = ste / stt;
  fit.intercept_db = mean_e - fit.slope_db_per_s * mean_t;
  fit.t60 = -60.0 / fit.slope_db_per_s;
  fit.begin_s = static_cast<double>(begin) / sample_rate;
  fit.end_s = static_cast<double>(end) / sample_rate;
  fit.correlation = see > 0 ? ste / std::sqrt(stt * see) : 0;
  return fit;
}

}  // namespace percept::acoustics
