// demo::score_lag finds the delay of a shifted signal to a fraction of a sample, and the error
// left after it; RmsPeak's RMS and peak per component.

#include "loadcomp/demo/scoring.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace loadcomp::demo {
namespace {

constexpr double kDt = 0.002;

/// A smooth 3-axis signal at t.
Eigen::Vector3d signal(double t) {
  const double w = 2.0 * std::numbers::pi * 0.7;
  return {std::sin(w * t), std::cos(1.3 * w * t), 0.5 * std::sin(0.4 * w * t + 1.0)};
}

/// estimate[k] = signal(t_k − delay); truth[k] = signal(t_k), over 4 s.
void shifted(double delay, std::vector<Eigen::Vector3d>& estimate,
             std::vector<Eigen::Vector3d>& truth) {
  for (int k = 0; k < 2000; ++k) {
    estimate.push_back(signal(k * kDt - delay));
    truth.push_back(signal(k * kDt));
  }
}

TEST(ScoreLag, FindsTheDelayBetweenSamplesAndNoErrorAfterIt) {
  for (const double delay : {0.0, 0.0146, 0.061, -0.0041}) {
    std::vector<Eigen::Vector3d> estimate, truth;
    shifted(delay, estimate, truth);
    const LagScore s = score_lag(estimate, truth, 100, kDt);
    EXPECT_NEAR(s.lag, delay, 0.05 * kDt) << delay;
    EXPECT_LT(s.rms_aligned, 0.01 * std::max(s.rms, 1e-3)) << delay;
    // rms without shift, computed directly over the same samples.
    double sum = 0.0;
    for (std::size_t k = 100; k < estimate.size() - 5; ++k)
      sum += (estimate[k] - truth[k]).squaredNorm();
    EXPECT_NEAR(s.rms, std::sqrt(sum / static_cast<double>(estimate.size() - 5 - 100)), 1e-12);
  }
}

TEST(ScoreLag, NoiseIsWhatIsLeftAfterTheLag) {
  std::vector<Eigen::Vector3d> estimate, truth;
  shifted(0.01, estimate, truth);
  for (std::size_t k = 0; k < estimate.size(); ++k)  // ±0.01 on every axis, alternating
    estimate[k] += Eigen::Vector3d::Constant(k % 2 == 0 ? 0.01 : -0.01);
  const LagScore s = score_lag(estimate, truth, 100, kDt);
  EXPECT_NEAR(s.lag, 0.01, 0.1 * kDt);
  EXPECT_NEAR(s.rms_aligned, 0.01 * std::sqrt(3.0), 1e-3);
}

TEST(ScoreLag, RefusesSizesThatDoNotFitTheShifts) {
  std::vector<Eigen::Vector3d> estimate, truth;
  shifted(0.0, estimate, truth);
  EXPECT_THROW(score_lag(estimate, truth, 10, kDt), std::invalid_argument);  // first < max lag
  truth.pop_back();
  EXPECT_THROW(score_lag(estimate, truth, 100, kDt), std::invalid_argument);
}

TEST(RmsPeak, PerComponent) {
  RmsPeak<2> e;
  EXPECT_EQ(e.rms(), Eigen::Vector2d::Zero());
  e.add(Eigen::Vector2d(1.0, -2.0));
  e.add(Eigen::Vector2d(-3.0, 0.0));
  EXPECT_EQ(e.count(), 2u);
  EXPECT_DOUBLE_EQ(e.rms()(0), std::sqrt(5.0));
  EXPECT_DOUBLE_EQ(e.rms()(1), std::sqrt(2.0));
  EXPECT_EQ(e.peak(), Eigen::Vector2d(3.0, 2.0));
}

}  // namespace
}  // namespace loadcomp::demo
