#include "loadcomp/contact/low_pass.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/allocation_counter.hpp"

namespace loadcomp::contact {
namespace {

using Vector1 = Eigen::Matrix<double, 1, 1>;

LowPassParams critically_damped(int order, double cutoff, double sample_rate = 500.0) {
  LowPassParams p;
  p.type = LowPassParams::Type::kCriticallyDamped;
  p.order = order;
  p.cutoff = cutoff;
  p.sample_rate = sample_rate;
  return p;
}

/// The pole of each lag: p = exp(−ω₀/f_s), ω₀ = 2π f_c / √(2^{1/N} − 1).
double pole(int order, double cutoff, double sample_rate) {
  return std::exp(-2.0 * std::numbers::pi * cutoff / std::sqrt(std::pow(2.0, 1.0 / order) - 1.0) /
                  sample_rate);
}

TEST(LowPass, CriticallyDampedIsNEqualMatchedLags) {
  for (int order : {1, 2, 3, 4, 7}) {
    for (double cutoff : {1.0, 15.0, 60.0}) {
      const LowPass<1> f(critically_damped(order, cutoff));
      ASSERT_EQ(f.sections().count, (order + 1) / 2);
      const double p = pole(order, cutoff, 500.0);
      // Independent: |H|² of one lag (1 − p)/(1 − p z⁻¹) at z = e^{iw}, to the N-th power.
      for (double freq : {0.0, 0.5 * cutoff, cutoff, 3.0 * cutoff, 200.0}) {
        const double w = 2.0 * std::numbers::pi * freq / 500.0;
        const double lag2 = (1 - p) * (1 - p) / (1 - 2 * p * std::cos(w) + p * p);
        EXPECT_NEAR(std::norm(f.response(freq)), std::pow(lag2, order), 1e-12)
            << "N=" << order << " fc=" << cutoff << " f=" << freq;
      }
      EXPECT_NEAR(std::abs(f.response(0.0)), 1.0, 1e-12);
      // Half power at the cutoff, as the analog prototype, while f_c ≪ f_s.
      if (cutoff <= 15.0) {
        EXPECT_NEAR(std::norm(f.response(cutoff)), 0.5, 0.02) << "N=" << order << " fc=" << cutoff;
      }
    }
  }
}

TEST(LowPass, CriticallyDampedNeverOvershootsAndDelaysByNOverOmega0) {
  for (int order : {1, 2, 3, 5}) {
    LowPass<1> f(critically_damped(order, 15.0));
    double previous = 0.0, y = 0.0;
    for (int k = 0; k < 2000; ++k) {  // step: monotone rise to 1, never above
      y = f.filter(Vector1::Constant(1.0))(0);
      ASSERT_GE(y, previous - 1e-15) << k;
      ASSERT_LE(y, 1.0 + 1e-12) << k;
      previous = y;
    }
    EXPECT_NEAR(y, 1.0, 1e-9);
    // A ramp comes out delayed by N·p/(1 − p) samples (each matched lag: p/(1 − p)).
    f.reset();
    double u = 0.0;
    for (int k = 0; k < 4000; ++k) y = f.filter(Vector1::Constant(u = 0.001 * k))(0);
    const double p = pole(order, 15.0, 500.0);
    EXPECT_NEAR((u - y) / 0.001, order * p / (1 - p), 1e-6) << order;
  }
}

TEST(LowPass, ButterworthIsThePapersDesign) {
  const LowPassParams paper = LowPassParams::paper();
  EXPECT_EQ(paper.type, LowPassParams::Type::kButterworth);
  EXPECT_EQ(paper.order, 4);
  EXPECT_EQ(paper.cutoff, 2.5);
  LowPass<2> f(paper);
  ButterworthFilter<2> b(ButterworthParams{});
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector2d x(std::sin(0.05 * k), k % 7 == 0 ? 1.0 : -0.3);
    ASSERT_EQ(f.filter(x), b.filter(x)) << k;
  }
  EXPECT_NEAR(20 * std::log10(std::abs(f.response(2.5))), -10 * std::log10(2.0), 1e-9);
}

TEST(LowPass, DefaultIsSecondOrderCriticallyDampedAt15Hz) {
  const LowPassParams d;
  EXPECT_EQ(d.type, LowPassParams::Type::kCriticallyDamped);
  EXPECT_EQ(d.order, 2);
  EXPECT_EQ(d.cutoff, 15.0);
  // 12 ms of low-frequency delay (2·p/(1 − p) samples) against the paper's 170 ms (group
  // delay at DC).
  const LowPass<1> f(d), paper(LowPassParams::paper());
  const auto delay = [](const LowPass<1>& g) {
    const double df = 0.01;
    return -(std::arg(g.response(df)) - std::arg(g.response(0.0))) / (2 * std::numbers::pi * df);
  };
  const double p = pole(2, 15.0, 500.0);
  EXPECT_NEAR(delay(f), 2 * p / (1 - p) / 500.0, 1e-6);
  EXPECT_NEAR(delay(f), 0.0118, 0.0002);
  EXPECT_NEAR(delay(paper), 0.170, 0.005);
}

TEST(LowPass, RejectsBadParamsNamingTheField) {
  const auto message = [](LowPassParams p) {
    try {
      LowPass<1> f(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  LowPassParams p;
  p.order = 0;
  EXPECT_NE(message(p).find("low_pass.order"), std::string::npos);
  p.order = 2 * kMaxSections + 1;
  EXPECT_NE(message(p).find("low_pass.order"), std::string::npos);
  p = LowPassParams{};
  p.cutoff = 250.0;
  EXPECT_NE(message(p).find("low_pass.cutoff: must be below half the sample rate"), std::string::npos);
  p = LowPassParams{};
  p.sample_rate = 0.0;
  EXPECT_NE(message(p).find("low_pass.sample_rate"), std::string::npos);
  p = LowPassParams{};
  p.type = static_cast<LowPassParams::Type>(7);
  EXPECT_NE(message(p).find("low_pass.type"), std::string::npos);
}

TEST(LowPass, FilterDoesNotAllocate) {
  LowPass<6> f(LowPassParams{});
  const Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Ones();
  Eigen::Matrix<double, 6, 1> y;
  test::AllocationCounter c;
  for (int k = 0; k < 100; ++k) y = f.filter(x);
  f.reset_to(x);
  f.reset();
  EXPECT_EQ(c.count(), 0u);
  EXPECT_TRUE(y.allFinite());
}

}  // namespace
}  // namespace loadcomp::contact
