// The contact chain on the simulator, for the paper's 1 kg cylinder (sim::ClosedLoop's defaults)
// and a 25 kg payload on a large sensor: the free-motion residual, push detection, its delay,
// false positives and what an impact leaks, for the paper's chain and the alternatives
// (demo/include/loadcomp/demo/payload_scenarios.hpp). Prints the table of docs/contact.md.

#include <algorithm>
#include <cstdio>
#include <deque>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "loadcomp/demo/payload_scenarios.hpp"
#include "estimation/variants.hpp"

namespace loadcomp::contact {
namespace {

namespace scenarios = demo::scenarios;

struct Chain {
  std::string name;
  ContactEstimatorParams params;
  estimation::PoseDifferentiatorParams differentiator;  ///< the default but for the paper's row
};

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The paper's chain and threshold (config/paper.yaml), run with the paper's filters.
ContactEstimatorParams paper() { return ContactEstimatorParams{}.with_paper_chain(); }
const estimation::PoseDifferentiatorParams kPaperFilters = estimation::PoseDifferentiatorParams::paper();

/// The default with a 50 ms running median in front.
ContactEstimatorParams median_chain() {
  ContactEstimatorParams p;
  p.filter.median_window = 0.05;
  return p;
}

std::vector<Chain> chains() {
  std::vector<Chain> c;
  c.push_back({"paper: its filters, Butterworth 4 / 2.5 Hz, Eq. 31-32", paper(), kPaperFilters});
  c.push_back({"Butterworth 4 / 2.5 Hz, Eq. 31-32", paper(), {}});
  ContactEstimatorParams p;
  p.filter = ContactFilterParams::paper();
  p.low_pass = LowPassParams::paper();
  c.push_back({"Butterworth 4 / 2.5 Hz, default threshold", p, {}});
  p = ContactEstimatorParams{};
  p.filter = ContactFilterParams::paper();
  c.push_back({"critically damped 2 / 15 Hz alone", p, {}});
  p = ContactEstimatorParams{};
  p.filter.median_window = 0.05;
  p.filter.rate_limit.setConstant(kInf);
  c.push_back({"median 50 ms + CD 2 / 15 Hz", p, {}});
  c.push_back({"median 50 ms + rate limit + CD 2 / 15 Hz", median_chain(), {}});
  c.push_back({"default: rate limit 100 N/s + CD 2 / 15 Hz", ContactEstimatorParams{}, {}});
  return c;
}

/// The 25 kg payload on the large sensor with the paper's sensor noise (σ 0.03 N, 8e-4 N·m).
scenarios::Payload heavy_paper_noise() {
  scenarios::Payload p = scenarios::heavy();
  p.name = "25 kg, paper's sensor noise";
  p.sensor.noise_std = sim::FtSensorParams{}.noise_std;
  return p;
}

TEST(DetectionChain, TableAndFloors) {
  const std::vector<Chain> all = chains();
  const std::vector<scenarios::Payload> payloads = {scenarios::light(), scenarios::heavy(),
                                                    heavy_paper_noise()};
  std::vector<std::vector<scenarios::Scores>> scores(payloads.size());
  scenarios::print_header();
  for (std::size_t j = 0; j < payloads.size(); ++j) {
    for (const Chain& chain : all) {
      scores[j].push_back(scenarios::evaluate(payloads[j], chain.params, chain.differentiator));
      scenarios::print_row(chain.name, payloads[j], scores[j].back());
    }
  }
  const scenarios::Scores& paper_light = scores[0].front();
  const scenarios::Scores& light = scores[0].back();
  // The paper's chain as measured here (its 2.5 Hz Butterworth costs ≈ 170 ms).
  EXPECT_GT(paper_light.delay_max, 0.2);
  EXPECT_EQ(paper_light.hand_guiding_false, 0);
  // The default chain on the 1 kg cylinder.
  EXPECT_GE(light.detection_share, 0.82);
  EXPECT_LE(light.delay_max, 0.14);
  EXPECT_EQ(light.undetected_pushes, 0);
  EXPECT_EQ(light.free_motion_false, 0);
  EXPECT_EQ(light.hand_guiding_false, 0);
  EXPECT_LE(light.impact_leak, paper_light.impact_leak);
  EXPECT_FALSE(light.offset_refused);
  // The 25 kg payload, default configuration but for the load and the sensor's range: the rest
  // window is accepted in both runs, no false positive outside the guard windows.
  for (std::size_t j = 1; j < payloads.size(); ++j) {
    const scenarios::Scores& heavy = scores[j].back();
    EXPECT_FALSE(heavy.offset_refused) << payloads[j].name;
    EXPECT_EQ(heavy.hand_guiding_false, 0) << payloads[j].name;
    EXPECT_LE(heavy.impact_leak, scores[j].front().impact_leak) << payloads[j].name;
  }
}

TEST(DetectionChain, TheDefaultRateLimitHalvesTheLeakThatTheFasterOnesAllow) {
  // The rate limit of the default chain against faster ones (torque limits in proportion):
  // at 150 N/s the 1 kg knock leaks more than through the paper's configuration, at 120 and
  // 100 N/s less; the 25 kg pushes wait a little longer with each lower limit.
  const scenarios::Scores paper_light =
      scenarios::evaluate(scenarios::light(), paper(), kPaperFilters);
  std::vector<scenarios::Scores> light, heavy;
  for (const double limit : {150.0, 120.0, 100.0}) {
    ContactEstimatorParams p;
    p.filter.rate_limit << Eigen::Vector3d::Constant(limit), Eigen::Vector3d::Constant(limit / 5);
    light.push_back(scenarios::evaluate(scenarios::light(), p));
    heavy.push_back(scenarios::evaluate(scenarios::heavy(), p));
    std::printf("rate limit %.0f N/s: 1 kg knock leak %.2f N (paper's configuration %.2f N), "
                "25 kg detection %.3f, mean delay %.0f ms\n", limit, light.back().impact_leak,
                paper_light.impact_leak, heavy.back().detection_share,
                1e3 * heavy.back().delay_mean);
    EXPECT_EQ(heavy.back().hand_guiding_false, 0) << limit;
  }
  // Measured: leak 0.92, 0.55, 0.31 N against 0.88 N; mean delay 123, 136, 138 ms.
  EXPECT_GT(light[0].impact_leak, paper_light.impact_leak);
  EXPECT_LE(light[1].impact_leak, paper_light.impact_leak);
  EXPECT_LT(light[2].impact_leak, 0.7 * light[1].impact_leak);
  EXPECT_LT(heavy[0].delay_mean, heavy[2].delay_mean);
  EXPECT_EQ(ContactEstimatorParams{}.filter.rate_limit(0), 100.0);
  EXPECT_EQ(ContactEstimatorParams{}.filter.rate_limit(3), 20.0);
}

TEST(DetectionChain, TheLoopsOwnCommandDetectsTheHeavyPushes) {
  // Hand guiding with the servo model fed the pipeline's references (its residual tuning,
  // test::servo_params), the default chain and threshold, against the pose-only default.
  for (const scenarios::Payload& payload : {scenarios::light(), scenarios::heavy()}) {
    scenarios::Scores pose_only, servo;
    for (const bool with_servo : {false, true}) {
      sim::ClosedLoop loop = scenarios::hand_guiding(
          payload, ContactEstimatorParams{}, 0,
          with_servo ? test::servo_params(15.0) : estimation::PoseDifferentiatorParams{});
      scenarios::Scores& s = with_servo ? servo : pose_only;
      scenarios::score_hand_guiding(loop.run(), payload, s);
      s.offset_refused = scenarios::refused(loop.log());
      std::printf("%s, %s: detection %.3f, delay mean / max %.0f / %.0f ms (%d missed), "
                  "false positives %d, impact human output %.2f N\n", payload.name.c_str(),
                  with_servo ? "servo model" : "pose only", s.detection_share, 1e3 * s.delay_mean,
                  1e3 * s.delay_max, s.undetected_pushes, s.hand_guiding_false, s.impact_leak);
    }
    EXPECT_FALSE(servo.offset_refused);
    EXPECT_EQ(servo.hand_guiding_false, 0) << payload.name;
    EXPECT_GE(servo.detection_share, pose_only.detection_share) << payload.name;
  }
}

TEST(DetectionChain, DefaultLeaksNoMoreThanThePapersForAnyKnock) {
  // 40 N half-sines of 10 to 80 ms on the cylinder at rest: the rate limit cuts each to a ramp,
  // below what the paper's Butterworth lets through; a 50 ms median in front removes those up to
  // 24 ms whole.
  std::printf("| impact | paper: filtered / human | default: filtered / human | with median: filtered / human |\n"
              "| --- | --- | --- | --- |\n");
  for (double duration : {0.010, 0.015, 0.020, 0.025, 0.030, 0.040, 0.060, 0.080}) {
    scenarios::Payload p = scenarios::light();
    p.pushes.clear();
    p.impacts = {{2.0, duration, {0, 40, 0}, {0, -0.0575, 0.038}}};
    p.duration = 3.0;
    scenarios::Scores paper_scores, default_scores, median_scores;
    sim::ClosedLoop a = scenarios::hand_guiding(p, paper(), 0, kPaperFilters);
    scenarios::score_hand_guiding(a.run(), p, paper_scores);
    sim::ClosedLoop b = scenarios::hand_guiding(p, ContactEstimatorParams{});
    scenarios::score_hand_guiding(b.run(), p, default_scores);
    sim::ClosedLoop c = scenarios::hand_guiding(p, median_chain());
    scenarios::score_hand_guiding(c.run(), p, median_scores);
    std::printf("| 40 N, %.0f ms | %.2f / %.2f N | %.2f / %.2f N | %.2f / %.2f N |\n", 1e3 * duration,
                paper_scores.impact_filtered, paper_scores.impact_leak,
                default_scores.impact_filtered, default_scores.impact_leak,
                median_scores.impact_filtered, median_scores.impact_leak);
    EXPECT_LE(default_scores.impact_leak, paper_scores.impact_leak) << duration;
    EXPECT_LE(median_scores.impact_leak, paper_scores.impact_leak) << duration;
    EXPECT_EQ(default_scores.hand_guiding_false, 0);
    if (duration <= 0.024) {
      EXPECT_EQ(median_scores.impact_leak, 0.0) << duration;
    }
  }
}

/// Free-motion false positives of a ContactEstimator run over `log` with σ replaced by one that
/// describes the differentiator's error: the largest |estimate − truth| of each component over
/// the last 50 ms, divided by the confidence (so that confidence·σ is that envelope).
int false_positives_with_honest_sigma(const std::vector<sim::StepRecord>& log,
                                      const ContactEstimatorParams& params) {
  ContactEstimator est(params);
  std::deque<Eigen::Matrix<double, 9, 1>> recent;
  int false_positives = 0;
  for (const sim::StepRecord& r : log) {
    Eigen::Matrix<double, 9, 1> e;
    e << (r.estimate.a_base_sensor - r.truth.a_base).cwiseAbs(),
        (r.estimate.omega_sensor - r.truth.omega_body).cwiseAbs(),
        (r.estimate.domega_sensor - r.truth.domega_body).cwiseAbs();
    recent.push_back(e);
    if (recent.size() > 25) recent.pop_front();
    Eigen::Matrix<double, 9, 1> envelope = Eigen::Matrix<double, 9, 1>::Zero();
    for (const auto& x : recent) envelope = envelope.cwiseMax(x);
    envelope /= params.threshold.confidence;
    MotionEstimate m = r.estimate;
    m.a_base_sensor_std = envelope.segment<3>(0);
    m.omega_sensor_std = envelope.segment<3>(3);
    m.domega_sensor_std = envelope.segment<3>(6);
    est.update(r.t, r.reading, m);
    // After the differentiator's start-up (its first estimates are its priors).
    if (r.t > 0.6 && est.estimate().offset_ready)
      false_positives += est.estimate().human.cwiseAbs().maxCoeff() > 0.0;
  }
  return false_positives;
}

TEST(DetectionChain, WithASigmaThatDescribesTheErrorTheHeavyFreeMotionHasNoFalsePositive) {
  // The thresholds follow whatever σ the differentiator gives. With a σ that describes its real
  // error (noise and lag; here from the truth), the threshold held over the filter's memory
  // covers the 25 kg free motion completely, with the errors of â, ω̂ and ω̂̇ added by magnitude
  // or in quadrature (Eq. 31): the load's bias adds to their root.
  for (const scenarios::Payload& payload : {scenarios::light(), scenarios::heavy()}) {
    sim::ClosedLoop fm = scenarios::free_motion(payload, ContactEstimatorParams{});
    const std::vector<sim::StepRecord>& log = fm.run();
    ContactEstimatorParams quadrature = fm.pipeline().params().contact;
    ContactEstimatorParams linear = quadrature;
    linear.threshold.propagation = UncertaintyThresholdParams::Propagation::kLinear;
    const int fp_quadrature = false_positives_with_honest_sigma(log, quadrature);
    const int fp_linear = false_positives_with_honest_sigma(log, linear);
    std::printf("%s free motion, σ from the true error: false positives %d (quadrature), %d (linear)\n",
                payload.name.c_str(), fp_quadrature, fp_linear);
    EXPECT_EQ(fp_linear, 0) << payload.name;
    EXPECT_EQ(fp_quadrature, 0) << payload.name;
  }
}

TEST(DetectionChain, TheDifferentiatorsErrorSigmaKeepsTheHeavyFreeMotionFreeOfFalsePositives) {
  // The paper's free motion with 2 % parameter errors, the default chain and threshold (the
  // load's bias added to the noise's root). With the constant-jerk differentiator publishing
  // what its estimate is off by (sigma error), neither load gives a false positive; with the
  // same filters' own σ (√P, which leaves out their lag) the 25 kg load does.
  for (const scenarios::Payload& payload : {scenarios::light(), scenarios::heavy()}) {
    int false_positives[2] = {0, 0};
    for (const estimation::DifferentiatorSigma sigma :
         {estimation::DifferentiatorSigma::kFilter, estimation::DifferentiatorSigma::kError}) {
      estimation::PoseDifferentiatorParams differentiator = test::constant_jerk_params();
      differentiator.sigma = sigma;
      sim::ClosedLoop loop = scenarios::free_motion(payload, ContactEstimatorParams{}, 0, differentiator);
      int& n = false_positives[sigma == estimation::DifferentiatorSigma::kError ? 1 : 0];
      for (const sim::StepRecord& r : loop.run()) n += r.contact.human.cwiseAbs().maxCoeff() > 0.0;
    }
    std::printf("%s free motion, constant_jerk: false positives %d (sigma filter), %d (sigma error)\n",
                payload.name.c_str(), false_positives[0], false_positives[1]);
    EXPECT_EQ(false_positives[1], 0) << payload.name;
    if (payload.load.mass() > 10.0) {
      EXPECT_GT(false_positives[0], 0);
    }
  }
}

}  // namespace
}  // namespace loadcomp::contact
