#include "loadcomp/estimation/frequency_response.hpp"

#include <cstdio>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "estimation/variants.hpp"
#include "loadcomp/estimation/steady_state.hpp"

namespace loadcomp::estimation {
namespace {

using test::Variant;
using test::variants;

std::vector<double> grid() {
  std::vector<double> f = {0.0, 0.2, 0.5};
  for (double x = 1.0; x <= 50.0; x += 1.0) f.push_back(x);
  return f;
}

const std::vector<FrequencyPoint>& response_of(const Variant& v) {
  static std::map<std::string, std::vector<FrequencyPoint>> cache;
  auto it = cache.find(v.name);
  if (it == cache.end()) it = cache.emplace(v.name, frequency_response(v.params, grid())).first;
  return it->second;
}

double at(const std::vector<FrequencyPoint>& r, double f, bool linear) {
  for (const FrequencyPoint& p : r)
    if (p.frequency == f) return FrequencyPoint::gain_db(linear ? p.linear : p.angular);
  return std::nan("");
}

double phase_at(const std::vector<FrequencyPoint>& r, double f, bool linear) {
  for (const FrequencyPoint& p : r)
    if (p.frequency == f) return FrequencyPoint::phase_deg(linear ? p.linear : p.angular);
  return std::nan("");
}

TEST(FrequencyResponse, EveryVariantIsExactAtDcAndFallsOffAt50Hz) {
  for (const Variant& v : variants()) {
    const auto& r = response_of(v);
    const GainPeak pl = linear_peak(r), pa = angular_peak(r);
    std::printf("%-28s a: peak %+5.2f dB at %4.1f Hz, 1 Hz %+6.2f deg, 20 Hz %+6.2f dB, 50 Hz %+6.2f dB"
                " | dw: peak %+5.2f dB at %4.1f Hz, 1 Hz %+6.2f deg, 20 Hz %+6.2f dB, 50 Hz %+6.2f dB\n",
                v.name.c_str(), pl.gain_db, pl.frequency, phase_at(r, 1.0, true), at(r, 20.0, true),
                at(r, 50.0, true), pa.gain_db, pa.frequency, phase_at(r, 1.0, false),
                at(r, 20.0, false), at(r, 50.0, false));
    EXPECT_NEAR(at(r, 0.0, true), 0.0, 0.01) << v.name;
    EXPECT_NEAR(at(r, 0.0, false), 0.0, 0.01) << v.name;
    EXPECT_LT(at(r, 50.0, true), -10.0) << v.name;
    EXPECT_LT(at(r, 50.0, false), -10.0) << v.name;
  }
}

TEST(FrequencyResponse, SimulationEqualsTheSteadyStateFilterResponse) {
  // The position filter, and the orientation filter about a fixed axis, are the chain filter of
  // steady_state.hpp: two independent computations of the same response.
  for (const Variant& v : variants()) {
    const auto& r = response_of(v);
    for (const FrequencyPoint& p : r) {
      if (p.frequency == 0.0) continue;
      std::complex<double> linear, angular;
      if (v.params.model == DifferentiatorModel::kConstantJerk) {
        ChainNoise<4> n;
        n.psd(3) = v.params.linear.constant_jerk.snap_psd.x();
        linear = chain_steady_state<4>(n, 1e-10, 0.002).relative_response(2, p.frequency);
        n.psd(3) = v.params.angular.constant_jerk.snap_psd.x();
        angular = chain_steady_state<4>(n, 1e-10, 0.002).relative_response(2, p.frequency);
      } else {
        ChainNoise<3> n;
        if (v.params.model == DifferentiatorModel::kPaper) n.density << 0.0, 5e-4, 5.0;
        else n.psd(2) = v.params.linear.constant_acceleration.jerk_psd.x();
        linear = chain_steady_state<3>(n, 1e-10, 0.002).relative_response(2, p.frequency);
        if (v.params.model != DifferentiatorModel::kPaper) n.psd(2) = v.params.angular.constant_acceleration.jerk_psd.x();
        angular = chain_steady_state<3>(n, 1e-10, 0.002).relative_response(2, p.frequency);
      }
      EXPECT_LT(std::abs(p.linear / linear - 1.0), 1e-3) << v.name << " " << p.frequency;
      // The additive-quaternion EKF is not the chain (its R is on four coefficients).
      if (v.params.angular.filter != AngularFilter::kEkf) {
        EXPECT_LT(std::abs(p.angular / angular - 1.0), 1e-3) << v.name << " " << p.frequency;
      }
    }
  }
}

TEST(FrequencyResponse, PaperModelLagsWithoutOvershoot) {
  const Variant paper = variants().front();
  ASSERT_EQ(paper.name, "paper/ekf");
  const auto& r = response_of(paper);
  EXPECT_LT(linear_peak(r).gain_db, 0.1);
  EXPECT_LT(angular_peak(r).gain_db, 0.1);
  // 15 ms of delay on a, 18 ms on ω̇: −5.4° and −6.5° at 1 Hz.
  EXPECT_NEAR(phase_at(r, 1.0, true), -360.0 * 0.015, 0.6);
  EXPECT_NEAR(phase_at(r, 1.0, false), -360.0 * 0.0177, 0.6);
}

TEST(FrequencyResponse, ConstantJerkHasNoLagAndABoundedOvershoot) {
  // The constant-jerk estimate has no first-order delay; its gain rises to a peak near its
  // corner, +6.5 dB at 10 Hz for â, +6.5 dB at 12 Hz for ω̂̇ (white snap: the same for every
  // snap_psd). At the compliant mount's 20 Hz â is attenuated.
  const auto r = frequency_response(test::constant_jerk_params(), grid());
  const GainPeak pl = linear_peak(r), pa = angular_peak(r);
  EXPECT_LT(std::abs(phase_at(r, 1.0, true)), 0.5);
  EXPECT_LT(std::abs(phase_at(r, 1.0, false)), 0.5);
  EXPECT_LT(pl.gain_db, 6.6);
  EXPECT_LT(pa.gain_db, 6.6);
  EXPECT_GE(pl.frequency, 8.0);
  EXPECT_LE(pl.frequency, 13.0);
  EXPECT_GE(pa.frequency, 8.0);
  EXPECT_LE(pa.frequency, 14.0);
  EXPECT_LT(at(r, 20.0, true), -3.0);
  EXPECT_LT(at(r, 20.0, false), 3.0);
}

TEST(FrequencyResponse, WhiteJerkOnTheJerkModelLowersThePeak) {
  // The compliant-mount tuning of docs/estimation.md: white jerk on top of the white snap
  // bounds the gain peak at +2 dB, at the cost of accuracy.
  const auto r = frequency_response(test::bounded_peak_params(), grid());
  std::printf("constant_jerk + white jerk: a peak %+.2f dB at %.0f Hz, dw peak %+.2f dB at %.0f Hz\n",
              linear_peak(r).gain_db, linear_peak(r).frequency, angular_peak(r).gain_db,
              angular_peak(r).frequency);
  EXPECT_LT(linear_peak(r).gain_db, 2.2);
  EXPECT_LT(angular_peak(r).gain_db, 2.2);
}

TEST(FrequencyResponse, RejectsFrequenciesOutsideTheSampledBand) {
  EXPECT_THROW(frequency_response(PoseDifferentiatorParams{}, {250.0}), std::invalid_argument);
  EXPECT_THROW(frequency_response(PoseDifferentiatorParams{}, {-1.0}), std::invalid_argument);
  PoseDifferentiatorParams bad;
  bad.max_dt = 0.0;
  EXPECT_THROW(frequency_response(bad, {1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace loadcomp::estimation
