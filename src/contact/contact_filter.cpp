#include "loadcomp/contact/contact_filter.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "loadcomp/core/validate.hpp"

namespace loadcomp::contact {

ContactFilterParams ContactFilterParams::paper() {
  ContactFilterParams p;
  p.median_window = 0.0;
  p.rate_limit.setConstant(std::numeric_limits<double>::infinity());
  return p;
}

void ContactFilterParams::validate(double sample_rate) const {
  require(std::isfinite(median_window) && median_window >= 0.0, "filter.median_window",
          "must be a non-negative number of seconds");
  const int n = median_samples(median_window, sample_rate);
  std::ostringstream what;
  what << "is " << n << " samples at " << sample_rate << " Hz, at most "
       << RunningMedian<6>::kMaxWindow << " are allowed";
  require(n <= RunningMedian<6>::kMaxWindow, "filter.median_window", what.str());
  require(!rate_limit.array().isNaN().any() && (rate_limit.array() > 0.0).all(),
          "filter.rate_limit", "must be positive (or infinite: no limit)");
}

int median_samples(double seconds, double sample_rate) noexcept {
  const long n = std::lround(0.5 * (seconds * sample_rate - 1.0));
  return 2 * static_cast<int>(std::max(n, 0L)) + 1;
}

ContactFilter::ContactFilter(const ContactFilterParams& params, const LowPassParams& low_pass)
    : params_(validated(params, validated(low_pass).sample_rate)),
      median_(median_samples(params_.median_window, low_pass.sample_rate)),
      rate_limiter_(params_.rate_limit, low_pass.sample_rate),
      low_pass_(low_pass) {
  SectionCascade<1> impulse(low_pass_.sections());
  constexpr int kMax = SlidingMax<6>::kMaxWindow;
  std::array<double, kMax> h{};
  double total = 0.0;
  for (int k = 0; k < kMax; ++k) {
    h[k] = std::abs(impulse.filter(Eigen::Matrix<double, 1, 1>::Constant(k == 0 ? 1.0 : 0.0))(0));
    total += h[k];
  }
  double sum = 0.0;
  int n = 0;
  while (n < kMax && sum < 0.99 * total) sum += h[n++];
  memory_samples_ = std::min(kMax, median_.window() + n - 1);
}

Vector6d ContactFilter::filter(const Vector6d& contact) noexcept {
  return low_pass_.filter(rate_limiter_.filter(median_.filter(contact)));
}

void ContactFilter::reset() noexcept {
  median_.reset();
  rate_limiter_.reset();
  low_pass_.reset();
}

}  // namespace loadcomp::contact
