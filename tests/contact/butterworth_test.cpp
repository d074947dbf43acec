#include "loadcomp/contact/butterworth.hpp"

#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "support/allocation_counter.hpp"

namespace loadcomp::contact {
namespace {

struct ReferenceCase {
  int order;
  double cutoff, sample_rate;
  std::vector<std::vector<double>> sos;  // b0 b1 b2 a1 a2 per section (a0 = 1)
};

// scipy.signal.butter(N, fc, fs=fs, output='sos'), scipy 1.10.1, printed with %.17g.
const std::vector<ReferenceCase> kScipy = {
    {1, 2.5, 500, {{0.015466291403103363, 0.015466291403103363, 0, -0.9690674171937933, 0}}},
    {2, 50, 1000,
     {{0.020083365564211236, 0.040166731128422471, 0.020083365564211236, -1.5610180758007182,
       0.64135153805756306}}},
    {3, 2.5, 500,
     {{3.7568380197512637e-06, 7.5136760395025275e-06, 3.7568380197512637e-06,
       -0.9690674171937933, 0},
      {1, 1, 0, -1.9681033112560975, 0.9690749308698331}}},
    {4, 2.5, 500,
     {{5.8451424331444867e-08, 1.1690284866288973e-07, 5.8451424331444867e-08,
       -1.9426382305401135, 0.94359727847036712},
      {1, 2, 1, -1.975269634851873, 0.97624479235943984}}},
    {5, 10, 200,
     {{5.9795780370003236e-05, 0.00011959156074000647, 5.9795780370003236e-05,
       -0.72654252800536101, 0},
      {1, 2, 1, -1.5216904260722459, 0.60000000000000009},
      {1, 1, 0, -1.7363101655347295, 0.82566454862066063}}},
    {6, 30, 100,
     {{0.070115413492453565, 0.14023082698490713, 0.070115413492453565, 0.32211918391007993,
       0.04239957598977552},
      {1, 2, 1, 0.36952737735124108, 0.19581571265583297},
      {1, 2, 1, 0.49595411891429331, 0.6049412425276679}}},
    {7, 0.5, 1000,
     {{2.3430195487367297e-20, 4.6860390974734593e-20, 2.3430195487367297e-20,
       -0.996863331833438, 0},
      {1, 2, 1, -1.9943451911436545, 0.99435503288316496},
      {1, 2, 1, -1.9960803125645115, 0.99609016286653818},
      {1, 1, 0, -1.9985929760475907, 0.99860283874916567}}},
    {4, 200, 500,
     {{0.43284664499029185, 0.8656932899805837, 0.43284664499029185, 1.0485995763626113,
       0.2961403575616694},
      {1, 2, 1, 1.3209134308194259, 0.63273879288527635}}},
    {3, 180, 500,
     {{0.40189898133052832, 0.80379796266105663, 0.40189898133052832, 0.36002215309575664, 0},
      {1, 1, 0, 0.9202973368357581, 0.44377580956530005}}},
};

ButterworthParams params(int order, double cutoff, double sample_rate) {
  ButterworthParams p;
  p.order = order;
  p.cutoff = cutoff;
  p.sample_rate = sample_rate;
  return p;
}

TEST(ButterworthDesign, SectionsEqualScipy) {
  for (const ReferenceCase& ref : kScipy) {
    SCOPED_TRACE("N=" + std::to_string(ref.order) + " fc=" + std::to_string(ref.cutoff) +
                 " fs=" + std::to_string(ref.sample_rate));
    const ButterworthDesign d(params(ref.order, ref.cutoff, ref.sample_rate));
    ASSERT_EQ(d.section_count(), static_cast<int>(ref.sos.size()));
    for (int k = 0; k < d.section_count(); ++k) {
      const SecondOrderSection& s = d.section(k);
      const std::vector<double>& r = ref.sos[k];
      // The first section carries the gain, which is tiny for low cutoffs: compare it relatively.
      const double b_scale = k == 0 ? std::abs(r[0]) : 1.0;
      EXPECT_NEAR(s.b0 / b_scale, r[0] / b_scale, 1e-12);
      EXPECT_NEAR(s.b1 / b_scale, r[1] / b_scale, 1e-12);
      EXPECT_NEAR(s.b2 / b_scale, r[2] / b_scale, 1e-12);
      EXPECT_NEAR(s.a1, r[3], 1e-12);
      EXPECT_NEAR(s.a2, r[4], 1e-12);
    }
  }
}

TEST(ButterworthDesign, UnitDcGainAndHalfPowerAtCutoff) {
  for (const ReferenceCase& ref : kScipy) {
    const ButterworthDesign d(params(ref.order, ref.cutoff, ref.sample_rate));
    // Exact in exact arithmetic; rounding of the coefficients grows as the poles near z = 1
    // (N = 7 at f_c/f_s = 5e-4 has 1 + a1 + a2 ≈ 1e-5 in its last section: 1.7e-11 error).
    EXPECT_NEAR(std::abs(d.response(0.0)), 1.0, ref.cutoff / ref.sample_rate < 0.001 ? 1e-10 : 1e-12);
    EXPECT_NEAR(20.0 * std::log10(std::abs(d.response(ref.cutoff))), -10.0 * std::log10(2.0),
                1e-9);
    // Monotone: well above the cutoff the magnitude keeps falling.
    EXPECT_LT(std::abs(d.response(std::min(2.0 * ref.cutoff, 0.49 * ref.sample_rate))),
              std::abs(d.response(ref.cutoff)));
  }
}

TEST(ButterworthDesign, RejectsBadParams) {
  EXPECT_THROW(ButterworthDesign(params(0, 2.5, 500)), std::invalid_argument);
  EXPECT_THROW(ButterworthDesign(params(ButterworthDesign::kMaxOrder + 1, 2.5, 500)),
               std::invalid_argument);
  EXPECT_THROW(ButterworthDesign(params(4, 250, 500)), std::invalid_argument);
  EXPECT_THROW(ButterworthDesign(params(4, -1, 500)), std::invalid_argument);
  EXPECT_THROW(ButterworthDesign(params(4, 2.5, 0)), std::invalid_argument);
  try {
    ButterworthDesign(params(4, 300, 500));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("low_pass.cutoff"), std::string::npos);
  }
}

TEST(ButterworthFilter, ZeroInputGivesZeroOutput) {
  ButterworthFilter<6> f(ButterworthParams{});
  for (int k = 0; k < 1000; ++k) EXPECT_EQ(f.filter(Eigen::Matrix<double, 6, 1>::Zero()).norm(), 0.0);
}

TEST(ButterworthFilter, StepSettlesToOneOnEveryChannel) {
  for (int order : {1, 2, 3, 4, 5, 8}) {
    ButterworthFilter<3> f(params(order, 2.5, 500));
    const Eigen::Vector3d step(1.0, -2.0, 0.5);
    Eigen::Vector3d y = Eigen::Vector3d::Zero();
    for (int k = 0; k < 10 * 500; ++k) y = f.filter(step);  // 10 s ≫ the 2.5 Hz settling time
    EXPECT_NEAR((y - step).cwiseAbs().maxCoeff(), 0.0, 1e-9) << "order " << order;
  }
}

TEST(ButterworthFilter, MatchesSectionsRunByHandAndResetToIsSteady) {
  // The impulse response equals the cascade evaluated independently in direct form I.
  const ButterworthParams p = params(5, 10, 200);
  ButterworthFilter<1> f(p);
  const ButterworthDesign& d = f.design();
  std::vector<double> x(200, 0.0);
  x[0] = 1.0;
  std::vector<double> u = x;
  for (int k = 0; k < d.section_count(); ++k) {
    const SecondOrderSection& s = d.section(k);
    std::vector<double> y(u.size(), 0.0);
    for (std::size_t n = 0; n < u.size(); ++n) {
      y[n] = s.b0 * u[n] + (n >= 1 ? s.b1 * u[n - 1] - s.a1 * y[n - 1] : 0.0) +
             (n >= 2 ? s.b2 * u[n - 2] - s.a2 * y[n - 2] : 0.0);
    }
    u = y;
  }
  for (std::size_t n = 0; n < x.size(); ++n)
    EXPECT_NEAR(f.filter(Eigen::Matrix<double, 1, 1>::Constant(x[n]))(0), u[n], 1e-15);

  ButterworthFilter<2> g(ButterworthParams{});
  const Eigen::Vector2d level(3.0, -7.0);
  g.reset_to(level);
  for (int k = 0; k < 100; ++k) EXPECT_NEAR((g.filter(level) - level).norm(), 0.0, 1e-9);
}

TEST(ButterworthFilter, FilterDoesNotAllocate) {
  ButterworthFilter<6> f(ButterworthParams{});
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Ones(), y;
  test::AllocationCounter c;
  for (int k = 0; k < 100; ++k) y = f.filter(x);
  f.reset_to(x);
  EXPECT_EQ(c.count(), 0u);
  EXPECT_TRUE(y.allFinite());
}

}  // namespace
}  // namespace loadcomp::contact
