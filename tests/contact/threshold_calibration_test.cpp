#include "loadcomp/contact/threshold_calibration.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "loadcomp/demo/payload_scenarios.hpp"
#include "support/allocation_counter.hpp"

namespace loadcomp::contact {
namespace {

namespace scenarios = demo::scenarios;

ContactEstimate sample(double t, const Vector6d& filtered, const Vector6d& uncertainty) {
  ContactEstimate e;
  e.t = t;
  e.offset_ready = true;
  e.filtered = filtered;
  e.uncertainty = uncertainty;
  return e;
}

TEST(ThresholdCalibration, SmallestScaleThatCoversEverySampleWithTheMargin) {
  const Vector6d f_min = (Vector6d() << 0.4, 0.4, 0.4, 0.1, 0.1, 0.1).finished();
  ThresholdCalibrationParams p;
  p.margin = 2.0;
  ThresholdCalibration fit(p, f_min);
  EXPECT_EQ(fit.scale(), Vector6d::Constant(p.min_scale));
  const Vector6d dF = (Vector6d() << 1.0, 2.0, 4.0, 0.1, 0.2, 0.5).finished();
  std::vector<ContactEstimate> log;
  for (int k = 0; k < 50; ++k) {
    const double a = std::sin(0.3 * k);
    log.push_back(sample(0.002 * k, (Vector6d() << 1.2 * a, -0.9 * a, 0.1 * a, 0.3 * a, 0.01, -0.2 * a).finished(),
                         dF * (1.0 + 0.5 * std::cos(0.2 * k))));
  }
  ContactEstimate not_ready = sample(1.0, Vector6d::Constant(100.0), dF);
  not_ready.offset_ready = false;
  log.push_back(not_ready);  // skipped
  for (const ContactEstimate& e : log) fit.add(e);
  EXPECT_EQ(fit.samples(), 50);
  const Vector6d s = fit.scale();
  // Independent: the threshold with s covers 2·|filtered| everywhere, and is tight somewhere.
  for (int i = 0; i < 6; ++i) {
    double tightest = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 50; ++k) {
      const double th = s(i) * log[k].uncertainty(i) + f_min(i);
      ASSERT_LE(2.0 * std::abs(log[k].filtered(i)), th * (1 + 1e-12)) << i << " " << k;
      tightest = std::min(tightest, th - 2.0 * std::abs(log[k].filtered(i)));
    }
    if (s(i) > p.min_scale) {
      EXPECT_NEAR(tightest, 0.0, 1e-12) << i;
    } else {
      EXPECT_GE(tightest, 0.0) << i;  // F_min alone covers it: the floor
    }
  }
  EXPECT_EQ(s(4), p.min_scale);  // 2·0.01 < 0.1
  EXPECT_EQ(fit_threshold_scale(log, f_min, p), s);
  // settle skips the first samples after the offset is known.
  ThresholdCalibrationParams settle = p;
  settle.settle = 0.049;
  ThresholdCalibration later(settle, f_min);
  for (const ContactEstimate& e : log) later.add(e);
  EXPECT_EQ(later.samples(), 50 - 25);
}

TEST(ThresholdCalibration, ValidatesAndDoesNotAllocate) {
  ThresholdCalibrationParams p;
  p.margin = 1.0;
  EXPECT_THROW(ThresholdCalibration(p, Vector6d::Zero()), std::invalid_argument);
  p = ThresholdCalibrationParams{};
  p.min_scale = 0.0;
  EXPECT_THROW(ThresholdCalibration(p, Vector6d::Zero()), std::invalid_argument);
  EXPECT_THROW(ThresholdCalibration(ThresholdCalibrationParams{}, -Vector6d::Ones()), std::invalid_argument);
  ThresholdCalibration fit(ThresholdCalibrationParams{}, Vector6d::Zero());
  const ContactEstimate e = sample(0.0, Vector6d::Ones(), Vector6d::Constant(2.0));
  test::AllocationCounter c;
  fit.add(e);
  EXPECT_EQ(c.count(), 0u);
  EXPECT_EQ(fit.scale(), Vector6d::Constant(0.75));  // 1.5·1/2
}

// The calibration path on the simulator: the 25 kg payload's free-motion log (the paper's test,
// 3 m/s², rotations to 90°) with the default chain and the paper's differentiator, whose σ
// (√diag P) leaves out its lag, so scale 1 lets the free motion through the dead-zone; the
// scale fitted on one run (margin 1.5) keeps runs with other noise and other parameter errors
// at zero, and hand guiding free of false positives.
TEST(ThresholdCalibration, FittedOnOneFreeMotionLogKeepsOthersFreeOfFalsePositives) {
  const scenarios::Payload heavy = scenarios::heavy();
  const estimation::PoseDifferentiatorParams paper = estimation::PoseDifferentiatorParams::paper();
  ContactEstimatorParams chain;
  sim::ClosedLoop fitting = scenarios::free_motion(heavy, chain, 0, paper);
  std::vector<ContactEstimate> log;
  for (const sim::StepRecord& r : fitting.run()) log.push_back(r.contact);
  const Vector6d scale = fit_threshold_scale(log, chain.threshold.f_min);
  std::printf("fitted scale: %.3f %.3f %.3f %.3f %.3f %.3f\n", scale(0), scale(1), scale(2),
              scale(3), scale(4), scale(5));
  scenarios::Scores unscaled;
  scenarios::score_free_motion(fitting.log(), unscaled);
  std::printf("scale 1: %d false positives in free motion\n", unscaled.free_motion_false);
  EXPECT_GT(unscaled.free_motion_false, 0);
  chain.threshold.scale = scale;
  for (std::uint64_t seed : {101u, 202u, 303u}) {
    scenarios::Scores s;
    sim::ClosedLoop other = scenarios::free_motion(heavy, chain, seed, paper);
    scenarios::score_free_motion(other.run(), s);
    EXPECT_EQ(s.free_motion_false, 0) << seed;
  }
  scenarios::Scores guided;
  sim::ClosedLoop hg = scenarios::hand_guiding(heavy, chain, 0, paper);
  scenarios::score_hand_guiding(hg.run(), heavy, guided);
  EXPECT_EQ(guided.hand_guiding_false, 0);
  std::printf("hand guiding with the fitted scale: detection %.3f, delay %.0f ms\n",
              guided.detection_share, 1e3 * guided.delay_max);
}

}  // namespace
}  // namespace loadcomp::contact
