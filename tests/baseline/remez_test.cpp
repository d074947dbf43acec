#include "loadcomp/baseline/remez.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "loadcomp/baseline/fir_filter.hpp"
#include "support/allocation_counter.hpp"

namespace loadcomp::baseline {
namespace {

constexpr double kPi = std::numbers::pi;

/// A design and scipy.signal.remez's taps for it (scipy 1.10.1), first ⌈N/2⌉ of them; the rest
/// follow by symmetry. Generated with
///   scipy.signal.remez(numtaps, bands, desired, weight=weights, fs=500)[:(numtaps+1)//2]
/// printed with %.17g.
struct Reference {
  const char* name;
  RemezParams params;
  std::vector<double> half_taps;
};

RemezParams spec(int numtaps, std::vector<double> bands, std::vector<double> desired,
                 std::vector<double> weights) {
  RemezParams p;
  p.numtaps = numtaps;
  p.bands = std::move(bands);
  p.desired = std::move(desired);
  p.weights = std::move(weights);
  p.sample_rate = 500.0;
  return p;
}

std::vector<Reference> references() {
  return {
      {"lowpass31",
       spec(31, {0, 20, 40, 250}, {1, 0}, {1, 1}),
       {0.0061317409954742249, -0.024837275574443481, -0.01813878340929451, -0.018364431197311189,
        -0.017842237925108584, -0.014344752801946645, -0.0070185395960340275,
        0.0043467415565306908, 0.019443816817701524, 0.037386435019650395, 0.056846727030583091,
        0.076269437594380929, 0.093802812455367673, 0.1077837813729889, 0.11677446363131039,
        0.11988236663779399}},
      {"lowpass51_paper",
       spec(51, {0, 20, 40, 250}, {1, 0}, {1, 1}),
       {-0.0043452185101595479, 0.0029225183246432275, 0.0036968527421632827,
        0.004885223612427581, 0.005988032219512076, 0.0065289677586258506, 0.0061062478867706825,
        0.0044296573606335422, 0.0014117252695444442, -0.0028017592626052943,
        -0.0077820563100541394, -0.012847546393405436, -0.017107496576033727,
        -0.019573956850574545, -0.019300755052969711, -0.015474177182559619,
        -0.0076326108073782014, 0.0042679353950187847, 0.019800433654240921,
        0.038037090110458006, 0.057653339463389096, 0.077021254793839131, 0.094423344054258881,
        0.10822328517309329, 0.11708816196671579, 0.12014319814834611}},
      {"lowpass51_narrow_weighted",
       spec(51, {0, 20, 30, 250}, {1, 0}, {1, 10}),
       {0.0089010986748698593, -0.0035713964190515887, -0.0048665503887378491,
        -0.0070470676026634597, -0.0098530277334841071, -0.013014347097552292,
        -0.016229758864176849, -0.019174876466474845, -0.021493107153205446,
        -0.022831000426767094, -0.022849923433098426, -0.021264677871953228,
        -0.017859667255072115, -0.01252521290933644, -0.005252064044013593, 0.0038110335547305173,
        0.014380188836828817, 0.02611993220295027, 0.038494894621036509, 0.050950089870438448,
        0.06287517342300232, 0.073663177631588014, 0.082732347961338965, 0.089601842173690577,
        0.093882353691043696, 0.095338682654057191}},
      {"lowpass32_even",
       spec(32, {0, 20, 40, 250}, {1, 0}, {1, 1}),
       {0.010139076104105074, -0.019863060106243564, -0.017221356818476537, -0.018146715715231881,
        -0.018607519587854331, -0.016710957255738193, -0.011304645481356804,
        -0.0019337277859787921, 0.011389778669579756, 0.028061081782393218, 0.047000011995897248,
        0.066696243405775332, 0.085417204835978519, 0.10138740464492862, 0.11303347116681425,
        0.11917181289540829}},
      {"bandpass41",
       spec(41, {0, 30, 50, 100, 120, 250}, {0, 1, 0}, {1, 1, 1}),
       {0.0093151834200298038, 0.0023568804375108561, -0.0018858020333079987,
        -0.01907713757600971, -0.015035131373388081, 0.0014236057827452602,
        -0.0035094589672365786, -0.019468361664370548, -0.0098640413042821624,
        0.026321707872831491, 0.047219118165824289, 0.024599356790535733, -0.0071697530427930929,
        0.0056006006263434127, 0.038592340015187625, 0.00015248637734787361,
        -0.12228238739711202, -0.1915714102275653, -0.074800549591709384, 0.15850375003321449,
        0.27884096421757526}},
  };
}

/// The real amplitude A(f) = e^{i2πf/f_s·(N−1)/2}·H(f) of symmetric taps, f in Hz.
double amplitude(const std::vector<double>& h, double f, double fs) {
  std::complex<double> H = 0.0;
  const double M = 0.5 * (static_cast<double>(h.size()) - 1.0);
  for (std::size_t n = 0; n < h.size(); ++n)
    H += h[n] * std::polar(1.0, -2.0 * kPi * f / fs * (static_cast<double>(n) - M));
  return H.real();
}

/// Local extrema of the weighted error W(D − A) on a fine grid of each band, band edges included.
std::vector<double> error_extrema(const RemezParams& p, const std::vector<double>& h) {
  std::vector<double> extrema;
  for (std::size_t b = 0; b < p.desired.size(); ++b) {
    const int points = 4000;
    std::vector<double> e(points + 1);
    for (int i = 0; i <= points; ++i) {
      const double f = p.bands[2 * b] + (p.bands[2 * b + 1] - p.bands[2 * b]) * i / points;
      e[i] = p.weights[b] * (p.desired[b] - amplitude(h, f, p.sample_rate));
    }
    for (int i = 0; i <= points; ++i) {
      const bool left = i == 0 || std::abs(e[i]) >= std::abs(e[i - 1]);
      const bool right = i == points || std::abs(e[i]) > std::abs(e[i + 1]);
      const bool same_sign_neighbours =
          (i == 0 || e[i] * e[i - 1] > 0.0) && (i == points || e[i] * e[i + 1] > 0.0);
      if (left && right && same_sign_neighbours) extrema.push_back(e[i]);
    }
  }
  return extrema;
}

TEST(Remez, TapsMatchScipy) {
  // Same grid, exchange and stopping rule as scipy: the taps agree to rounding (≤ 2.2e-16 seen).
  for (const Reference& ref : references()) {
    SCOPED_TRACE(ref.name);
    const RemezDesign d = design_remez(ref.params);
    const int N = ref.params.numtaps;
    ASSERT_EQ(static_cast<int>(d.taps.size()), N);
    ASSERT_EQ(static_cast<int>(ref.half_taps.size()), (N + 1) / 2);
    for (int n = 0; n < (N + 1) / 2; ++n) {
      EXPECT_NEAR(d.taps[n], ref.half_taps[n], 1e-14) << "tap " << n;
      EXPECT_NEAR(d.taps[N - 1 - n], ref.half_taps[n], 1e-14) << "tap " << N - 1 - n;
    }
    EXPECT_GE(d.iterations, 1);
    EXPECT_LT(d.iterations, ref.params.max_iterations);
  }
}

TEST(Remez, LinearPhaseSymmetricTaps) {
  for (const Reference& ref : references()) {
    SCOPED_TRACE(ref.name);
    const std::vector<double> h = design_remez(ref.params).taps;
    for (std::size_t n = 0; n < h.size(); ++n) EXPECT_EQ(h[n], h[h.size() - 1 - n]);
    // Linear phase: H(f)·e^{i2πf/f_s·(N−1)/2} is real.
    const double M = 0.5 * (static_cast<double>(h.size()) - 1.0);
    for (double f : {3.0, 17.0, 45.0, 111.0, 240.0}) {
      std::complex<double> H = 0.0;
      for (std::size_t n = 0; n < h.size(); ++n)
        H += h[n] * std::polar(1.0, -2.0 * kPi * f / 500.0 * (static_cast<double>(n) - M));
      EXPECT_NEAR(H.imag(), 0.0, 1e-14) << f << " Hz";
    }
  }
}

/// W(f)(D(f) − A(f)) at a frequency inside one of the bands.
double weighted_error(const RemezParams& p, const std::vector<double>& h, double f) {
  for (std::size_t b = 0; b < p.desired.size(); ++b)
    if (f >= p.bands[2 * b] - 1e-9 && f <= p.bands[2 * b + 1] + 1e-9)
      return p.weights[b] * (p.desired[b] - amplitude(h, f, p.sample_rate));
  ADD_FAILURE() << f << " Hz is in no band";
  return 0.0;
}

TEST(Remez, EquirippleAtTheExtremals) {
  // The alternation theorem: r+1 extremal frequencies where the weighted error of the taps is
  // ±δ with alternating sign (exactly, since the taps sample the levelled interpolant).
  for (const Reference& ref : references()) {
    SCOPED_TRACE(ref.name);
    const RemezDesign d = design_remez(ref.params);
    const int N = ref.params.numtaps;
    const int r = N % 2 == 1 ? (N + 1) / 2 : N / 2;
    ASSERT_EQ(static_cast<int>(d.extremal_frequencies.size()), r + 1);
    double previous = 0.0;
    for (double f : d.extremal_frequencies) {
      const double e = weighted_error(ref.params, d.taps, f);
      EXPECT_NEAR(std::abs(e), std::abs(d.deviation), 1e-9 * std::abs(d.deviation)) << f << " Hz";
      if (previous != 0.0) {
        EXPECT_LT(e * previous, 0.0) << f << " Hz";  // the sign alternates
      }
      previous = e;
    }
  }
}

TEST(Remez, EquirippleOverTheBands) {
  // Between the grid points (Δf = f_s/(2·16·r)) the ripple peaks exceed |δ| slightly: by up to
  // 0.64 % for the paper's filter (scipy's taps give the same: stopband peak 0.011453 vs
  // δ 0.011380) and 1.08 % for the narrow weighted one (its first stopband lobe). Every peak is
  // within [−0.1 %, +1.5 %] of |δ| and the peaks alternate, at least r+1 of them.
  for (const Reference& ref : references()) {
    SCOPED_TRACE(ref.name);
    const RemezDesign d = design_remez(ref.params);
    const std::vector<double> e = error_extrema(ref.params, d.taps);
    const int N = ref.params.numtaps;
    const int r = N % 2 == 1 ? (N + 1) / 2 : N / 2;
    const double delta = std::abs(d.deviation);
    int alternations = 0;
    double sign = 0.0;
    for (double v : e) {
      EXPECT_LE(std::abs(v), 1.015 * delta);
      EXPECT_GE(std::abs(v), 0.999 * delta);
      if (sign == 0.0 || v * sign < 0.0) ++alternations;
      sign = v > 0.0 ? 1.0 : -1.0;
    }
    EXPECT_GE(alternations, r + 1);
  }
}

TEST(Remez, PaperBaselineFir) {
  const RemezParams p = paper_baseline_fir_params();
  const std::vector<double> h = paper_baseline_fir();
  ASSERT_EQ(h.size(), 51u);
  EXPECT_EQ(p.sample_rate, 500.0);
  EXPECT_EQ(p.bands[1], 20.0);
  // δ ≈ 0.0114 (scipy.signal.freqz of the reference taps: passband deviation 0.011397, stopband
  // maximum 0.011453): ±0.1 dB passband, ≤ −38.8 dB stopband.
  for (double f = 0.0; f <= 20.0; f += 0.25) EXPECT_NEAR(amplitude(h, f, 500.0), 1.0, 0.0115);
  for (double f = 40.0; f <= 250.0; f += 0.25) EXPECT_LE(std::abs(amplitude(h, f, 500.0)), 0.0115);
  const FirFilter<3> filter(h);
  EXPECT_DOUBLE_EQ(filter.group_delay_samples(), 25.0);
  EXPECT_DOUBLE_EQ(filter.group_delay(500.0), 0.050);
}

TEST(Remez, TapsOnlyOverloadMatches) {
  const std::vector<double> h = design_remez(31, {0, 20, 40, 250}, {1, 0}, {1, 1}, 500.0);
  EXPECT_EQ(h, design_remez(references()[0].params).taps);
}

void expect_invalid(const RemezParams& p, const std::string& field) {
  try {
    design_remez(p);
    ADD_FAILURE() << "no exception, expected one naming " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind(field + ":", 0), 0u) << e.what();
  }
}

TEST(Remez, RejectsBadSpecifications) {
  RemezParams p;
  p.numtaps = 2;
  expect_invalid(p, "numtaps");
  p = {};
  p.sample_rate = 0.0;
  expect_invalid(p, "sample_rate");
  p = {};
  p.bands = {0, 20, 40};
  expect_invalid(p, "bands");
  p = {};
  p.bands = {0, 20, 10, 250};  // overlapping
  expect_invalid(p, "bands");
  p = {};
  p.bands = {0, 20, 40, 300};  // above Nyquist
  expect_invalid(p, "bands");
  p = {};
  p.bands = {20, 20, 40, 250};  // empty band
  expect_invalid(p, "bands");
  p = {};
  p.weights = {1.0, 0.0};
  expect_invalid(p, "weights");
  p = {};
  p.weights = {1.0};
  expect_invalid(p, "weights");
  p = {};
  p.desired = {1.0, NAN};
  expect_invalid(p, "desired");
  p = {};
  p.numtaps = 32;
  p.desired = {0.0, 1.0};  // a type II high-pass is impossible
  expect_invalid(p, "desired");
  p = {};
  p.grid_density = 0;
  expect_invalid(p, "grid_density");
  p = {};
  p.max_iterations = 1;  // the exchange needs more than one iteration
  expect_invalid(p, "max_iterations");
}

// ---- FirFilter ----

TEST(FirFilter, ImpulseResponseIsTheTaps) {
  const std::vector<double> h = paper_baseline_fir();
  FirFilter<2> filter(h);
  ASSERT_EQ(filter.numtaps(), 51);
  for (std::size_t n = 0; n < h.size() + 5; ++n) {
    const Eigen::Vector2d u = n == 0 ? Eigen::Vector2d(1.0, -2.0) : Eigen::Vector2d::Zero();
    const Eigen::Vector2d y = filter.step(u);
    const double expected = n < h.size() ? h[n] : 0.0;
    EXPECT_DOUBLE_EQ(y.x(), expected) << n;
    EXPECT_DOUBLE_EQ(y.y(), -2.0 * expected) << n;
  }
}

TEST(FirFilter, DcGainIsTheSumOfTaps) {
  const std::vector<double> h = paper_baseline_fir();
  FirFilter<1> filter(h);
  double sum = 0.0;
  for (double v : h) sum += v;
  EXPECT_DOUBLE_EQ(filter.dc_gain(), sum);
  Eigen::Matrix<double, 1, 1> u;
  u << 3.0;
  double y = 0.0;
  // Start-up transient: the step response is the running sum of the taps.
  double running = 0.0;
  for (std::size_t n = 0; n < 3 * h.size(); ++n) {
    y = filter.step(u)(0);
    if (n < h.size()) running += h[n];
    EXPECT_NEAR(y, 3.0 * running, 1e-14) << n;
  }
  EXPECT_NEAR(y, 3.0 * sum, 1e-14);
  filter.reset_to(u);
  EXPECT_NEAR(filter.step(u)(0), 3.0 * sum, 1e-14);
}

TEST(FirFilter, ZeroInputGivesZeroOutput) {
  using Vector6 = FirFilter<6>::Vector;
  FirFilter<6> filter(paper_baseline_fir());
  for (int n = 0; n < 200; ++n) EXPECT_TRUE(filter.step(Vector6::Zero()).isZero(0.0));
  // And again after a reset that forgets a non-zero history.
  filter.step(Vector6::Ones());
  filter.reset();
  for (int n = 0; n < 100; ++n) EXPECT_TRUE(filter.step(Vector6::Zero()).isZero(0.0));
}

TEST(FirFilter, DelaysASinusoidByTheGroupDelay) {
  // A 5 Hz sinusoid (passband) comes out delayed by (N−1)/2 = 25 samples, scaled by A(5 Hz).
  const std::vector<double> h = paper_baseline_fir();
  FirFilter<1> filter(h);
  const double fs = 500.0, f = 5.0, gain = amplitude(h, f, fs);
  for (int n = 0; n < 400; ++n) {
    Eigen::Matrix<double, 1, 1> u;
    u << std::sin(2.0 * kPi * f * n / fs);
    const double y = filter.step(u)(0);
    if (n >= 51) {
      EXPECT_NEAR(y, gain * std::sin(2.0 * kPi * f * (n - filter.group_delay_samples()) / fs),
                  1e-12);
    }
  }
}

TEST(FirFilter, StepDoesNotAllocate) {
  FirFilter<6> filter(paper_baseline_fir());
  Eigen::Matrix<double, 6, 1> u = Eigen::Matrix<double, 6, 1>::LinSpaced(-1.0, 1.0);
  Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero();
  {
    loadcomp::test::AllocationCounter c;
    for (int n = 0; n < 500; ++n) sum += filter.step(u * std::cos(0.1 * n));
    filter.reset();
    filter.reset_to(u);
    sum += filter.step(u);
    EXPECT_EQ(c.count(), 0u);
  }
  EXPECT_TRUE(sum.allFinite());
}

TEST(FirFilter, RejectsBadTaps) {
  EXPECT_THROW(FirFilter<1>(std::vector<double>{}), std::invalid_argument);
  EXPECT_THROW(FirFilter<1>(std::vector<double>{1.0, INFINITY}), std::invalid_argument);
}

}  // namespace
}  // namespace loadcomp::baseline
