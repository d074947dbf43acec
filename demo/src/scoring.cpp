#include "loadcomp/demo/scoring.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace loadcomp::demo {

LagScore score_lag(const std::vector<Eigen::Vector3d>& estimate,
                   const std::vector<Eigen::Vector3d>& truth, std::size_t first, double dt,
                   int max_lead, int max_lag) {
  if (max_lead < 0 || max_lag < 0 || estimate.size() != truth.size() ||
      first < static_cast<std::size_t>(max_lag) ||
      first + static_cast<std::size_t>(max_lead) >= estimate.size())
    throw std::invalid_argument("score_lag: sizes do not fit the shifts");
  const std::size_t n = estimate.size() - static_cast<std::size_t>(max_lead);
  std::vector<double> mse(static_cast<std::size_t>(max_lead + max_lag + 1), 0.0);
  for (int s = -max_lead; s <= max_lag; ++s) {
    double sum = 0.0;
    for (std::size_t k = first; k < n; ++k)
      sum += (estimate[k] - truth[static_cast<std::size_t>(static_cast<long>(k) - s)]).squaredNorm();
    mse[static_cast<std::size_t>(s + max_lead)] = sum / static_cast<double>(n - first);
  }
  LagScore out;
  out.rms = std::sqrt(mse[static_cast<std::size_t>(max_lead)]);
  const auto best = static_cast<int>(std::min_element(mse.begin(), mse.end()) - mse.begin());
  double shift = best - max_lead, m = mse[static_cast<std::size_t>(best)];
  if (best > 0 && best + 1 < static_cast<int>(mse.size())) {
    const double l = mse[static_cast<std::size_t>(best - 1)];
    const double r = mse[static_cast<std::size_t>(best + 1)];
    const double den = l - 2.0 * m + r;
    if (den > 0.0) {
      const double d = 0.5 * (l - r) / den;
      shift += d;
      m -= 0.25 * (l - r) * d;
    }
  }
  out.lag = shift * dt;
  out.rms_aligned = std::sqrt(std::max(m, 0.0));
  return out;
}

}  // namespace loadcomp::demo
