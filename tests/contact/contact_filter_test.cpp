#include "loadcomp/contact/contact_filter.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "support/allocation_counter.hpp"

namespace loadcomp::contact {
namespace {

TEST(ContactFilter, IsMedianThenRateLimitThenLowPass) {
  ContactFilterParams p;  // the default chain with a 50 ms median
  p.median_window = 0.05;
  const LowPassParams lp;
  ContactFilter f(p, lp);
  EXPECT_EQ(f.median_window_samples(), 25);  // 50 ms at 500 Hz
  EXPECT_EQ(ContactFilter(ContactFilterParams{}, lp).median_window_samples(), 1);  // off by default
  RunningMedian<6> median(25);
  RateLimiter<6> limiter(p.rate_limit, lp.sample_rate);
  LowPass<6> low_pass(lp);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> normal;
  for (int k = 0; k < 1000; ++k) {
    Vector6d x;
    for (int i = 0; i < 6; ++i) x(i) = 3.0 * std::sin(0.01 * k * (i + 1)) + normal(rng);
    ASSERT_EQ(f.filter(x), low_pass.filter(limiter.filter(median.filter(x)))) << k;
  }
}

TEST(ContactFilter, PaperChainIsTheButterworthAlone) {
  ContactFilter f(ContactFilterParams::paper(), LowPassParams::paper());
  EXPECT_EQ(f.median_window_samples(), 1);
  ButterworthFilter<6> b(ButterworthParams{});
  for (int k = 0; k < 500; ++k) {
    const Vector6d x = Vector6d::Constant(k % 11 == 0 ? 40.0 : std::cos(0.02 * k));
    ASSERT_EQ(f.filter(x), b.filter(x)) << k;
  }
}

/// The largest output, the time it first reaches 9.99 N and the smallest output of a 10 N push
/// (0.3 s raised-cosine ramps) with a 40 N 15 ms knock on its plateau.
struct PushAndKnock {
  double peak = 0.0, reached = -1.0, below = 0.0;
};
PushAndKnock push_and_knock(const ContactFilterParams& p) {
  ContactFilter f{p, LowPassParams{}};
  PushAndKnock r;
  for (int k = 0; k < 1500; ++k) {
    const double t = k / 500.0;
    const double ramp = std::min({1.0, t / 0.3, std::max(0.0, (2.0 - t) / 0.3)});
    double u = 5.0 * (1.0 - std::cos(std::numbers::pi * ramp));
    if (t > 1.0 && t < 1.015) u += 40.0 * std::sin(std::numbers::pi * (t - 1.0) / 0.015);
    const double y = f.filter(Vector6d::Constant(u))(0);
    r.peak = std::max(r.peak, y);
    if (r.reached < 0.0 && y >= 9.99) r.reached = t;
    r.below = std::min(r.below, y);
  }
  return r;
}

TEST(ContactFilter, DefaultCutsAKnockToARampAndFollowsAPushWithoutOvershoot) {
  // The rate limit lets at most 100 N/s × 15 ms = 1.5 N of the knock through; the push (52 N/s
  // at most) passes unchanged and the low-pass never overshoots it.
  const PushAndKnock d = push_and_knock(ContactFilterParams{});
  EXPECT_LE(d.peak, 10.0 + 100.0 * 0.015);
  EXPECT_GT(d.peak, 10.5);
  EXPECT_GE(d.below, 0.0);
  EXPECT_NEAR(d.reached, 0.3 + 0.012, 0.02);  // the low-pass's 12 ms late
  // With the 50 ms median the knock is gone whole, for the median's 24 ms more.
  ContactFilterParams median;
  median.median_window = 0.05;
  const PushAndKnock m = push_and_knock(median);
  EXPECT_LE(m.peak, 10.0 + 1e-9);
  EXPECT_GE(m.below, 0.0);
  EXPECT_NEAR(m.reached, 0.3 + 0.024 + 0.012, 0.02);
  // The paper's Butterworth alone overshoots the push and keeps part of the knock.
  ContactFilter paper{ContactFilterParams::paper(), LowPassParams::paper()};
  double peak = 0.0;
  for (int k = 0; k < 1500; ++k) {
    const double t = k / 500.0;
    const double u = t < 1.0 ? 10.0 : 10.0 + ((t < 1.015) ? 40.0 * std::sin(std::numbers::pi * (t - 1.0) / 0.015) : 0.0);
    peak = std::max(peak, paper.filter(Vector6d::Constant(u))(0));
  }
  EXPECT_GT(peak, 10.5);
}

TEST(ContactFilter, MemoryIsTheMedianWindowAndMostOfTheLowPassResponse) {
  // An impulse through the low-pass alone: what is left after memory − (L − 1) samples is
  // below 1 % of the response's total absolute sum.
  ContactFilterParams with_median;
  with_median.median_window = 0.05;
  for (const auto& [filter, low_pass] :
       {std::pair{with_median, LowPassParams{}}, std::pair{ContactFilterParams{}, LowPassParams{}},
        std::pair{ContactFilterParams::paper(), LowPassParams::paper()}}) {
    const ContactFilter f(filter, low_pass);
    const int tail_start = f.memory_samples() - f.median_window_samples() + 1;
    LowPass<1> g(low_pass);
    double total = 0.0, tail = 0.0;
    for (int k = 0; k < 5000; ++k) {
      const double h = std::abs(g.filter(Eigen::Matrix<double, 1, 1>::Constant(k == 0 ? 1.0 : 0.0))(0));
      total += h;
      if (k >= tail_start) tail += h;
    }
    EXPECT_LT(tail, 0.0101 * total);
    EXPECT_GT(tail, 0.005 * total);  // and not much longer than needed
  }
  // 99 % of the 15 Hz critically damped response: 23 samples (46 ms); a 50 ms median adds 25.
  EXPECT_EQ(ContactFilter(ContactFilterParams{}, LowPassParams{}).memory_samples(), 23);
  ContactFilterParams median;
  median.median_window = 0.05;
  EXPECT_EQ(ContactFilter(median, LowPassParams{}).memory_samples(), 25 + 23 - 1);
  EXPECT_GT(ContactFilter(ContactFilterParams::paper(), LowPassParams::paper()).memory_samples(), 200);
}

TEST(ContactFilter, MedianWindowIsTheNearestOddSampleCount) {
  EXPECT_EQ(median_samples(0.0, 500.0), 1);
  EXPECT_EQ(median_samples(0.05, 500.0), 25);
  EXPECT_EQ(median_samples(0.05, 1000.0), 51);
  EXPECT_EQ(median_samples(0.03, 500.0), 15);
  EXPECT_EQ(median_samples(0.001, 500.0), 1);
}

TEST(ContactFilter, RejectsBadParamsNamingTheField) {
  const auto message = [](const ContactFilterParams& p, const LowPassParams& lp) {
    try {
      ContactFilter f(p, lp);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ContactFilterParams p;
  p.median_window = -0.01;
  EXPECT_NE(message(p, LowPassParams{}).find("filter.median_window"), std::string::npos);
  p.median_window = 0.3;  // 151 samples at 500 Hz
  EXPECT_NE(message(p, LowPassParams{}).find("filter.median_window: is 151 samples at 500 Hz"),
            std::string::npos);
  p = ContactFilterParams{};
  p.rate_limit(4) = 0.0;
  EXPECT_NE(message(p, LowPassParams{}).find("filter.rate_limit"), std::string::npos);
  p.rate_limit(4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(p, LowPassParams{}).find("filter.rate_limit"), std::string::npos);
  LowPassParams lp;
  lp.cutoff = 300.0;
  EXPECT_NE(message(ContactFilterParams{}, lp).find("low_pass.cutoff"), std::string::npos);
}

TEST(ContactFilter, ZeroInputZeroOutputNoAllocation) {
  ContactFilterParams p;
  p.median_window = 0.05;
  ContactFilter f{p, LowPassParams{}};
  Vector6d y;
  test::AllocationCounter c;
  for (int k = 0; k < 200; ++k) {
    y = f.filter(Vector6d::Zero());
    ASSERT_EQ(y, Vector6d::Zero());
  }
  y = f.filter(Vector6d::Ones());
  f.reset();
  EXPECT_EQ(c.count(), 0u);
  EXPECT_EQ(f.filter(Vector6d::Zero()), Vector6d::Zero());
}

}  // namespace
}  // namespace loadcomp::contact
