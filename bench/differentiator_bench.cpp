/// @file Per-step latency of the pose differentiator in every variant (model × orientation
/// filter) and of its filters alone, of the KDL baseline, and of the paper's 9-state linear Kalman
/// filter written with orocos BFL (the peer).
///
/// Every benchmark iteration is one step on a precomputed 500 Hz pose stream: the standard
/// sinusoid with pose noise σ = 10 µm, 1e-5 rad, cycled through with time still increasing.
/// Before the benchmarks run, main() feeds the stream to LinearKalmanFilter<3> with the paper's
/// Q (per second, = Sec. V's per step at 2 ms) and to the BFL filter and aborts if their
/// estimates differ, so that the peer is known to do the same work.
/// Run: loadcomp_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>
#include <filter/extendedkalmanfilter.h>
#include <model/linearanalyticmeasurementmodel_gaussianuncertainty.h>
#include <model/linearanalyticsystemmodel_gaussianuncertainty.h>
#include <pdf/gaussian.h>
#include <pdf/linearanalyticconditionalgaussian.h>

#include "loadcomp/baseline/kdl_differentiator.hpp"
#include "loadcomp/estimation/error_state_quaternion_filter.hpp"
#include "loadcomp/estimation/linear_kalman_filter.hpp"
#include "loadcomp/estimation/pose_differentiator.hpp"
#include "loadcomp/estimation/quaternion_ekf.hpp"
#include "loadcomp/sim/pose_noise.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace {

using loadcomp::estimation::AngularFilter;
using loadcomp::estimation::DifferentiatorModel;
using loadcomp::estimation::DifferentiatorSigma;
using loadcomp::estimation::FlangePoseSample;
using loadcomp::estimation::PoseDifferentiator;
using loadcomp::estimation::PoseDifferentiatorParams;

constexpr double kDt = 0.002;  // s, 500 Hz (the paper's rate)

/// The paper's model and tuning (Sec. V): Q_l = diag(0, 1e-6, 1e-2) per 2 ms step, R_l = 1e-10.
struct PaperLinear {
  Eigen::Matrix<double, 9, 1> q_step =
      (Eigen::Matrix<double, 9, 1>() << 0, 0, 0, 1e-6, 1e-6, 1e-6, 1e-2, 1e-2, 1e-2).finished();
  Eigen::Vector3d measurement_noise = Eigen::Vector3d::Constant(1e-10);
  double initial_velocity_std = 1.0, initial_acceleration_std = 10.0;
};

/// LinearKalmanFilter<3> with the paper's Q per second.
loadcomp::estimation::LinearKalmanFilter<3> paper_linear_filter(const PaperLinear& paper) {
  loadcomp::estimation::LinearKalmanFilterParams<3> p;
  for (int axis = 0; axis < 3; ++axis)
    for (int i = 0; i < 3; ++i) p.noise[axis].density(i) = paper.q_step(3 * i + axis) / kDt;
  p.measurement_noise = paper.measurement_noise;
  p.initial_rate_std << paper.initial_velocity_std, paper.initial_acceleration_std;
  return loadcomp::estimation::LinearKalmanFilter<3>(p);
}

/// 10 s of noisy sensor poses at 500 Hz.
const std::vector<FlangePoseSample>& stream() {
  static const std::vector<FlangePoseSample> samples = [] {
    const auto traj = loadcomp::trajectory::SinusoidTrajectory::standard(10.0);
    loadcomp::sim::PoseNoise noise(10e-6, 1e-5, 42);
    std::vector<FlangePoseSample> s;
    for (int k = 0; k < static_cast<int>(traj.duration() / kDt); ++k) {
      const auto x = traj.at(k * kDt);
      s.push_back({x.t, noise.position(x.p_base), noise.orientation(x.q_base)});
    }
    return s;
  }();
  return samples;
}

/// The 9-state linear filter of Eq. 14–22 in BFL, state order [p v a] (each 3 base axes).
/// BFL's matrices and vectors index from 1.
class BflLinearFilter {
 public:
  BflLinearFilter(const PaperLinear& params, const Eigen::Vector3d& p0, double dt) {
    MatrixWrapper::Matrix A(9, 9);  // Eq. 21
    A = 0.0;
    for (unsigned i = 1; i <= 9; ++i) A(i, i) = 1.0;
    for (unsigned i = 1; i <= 3; ++i) {
      A(i, i + 3) = dt;
      A(i, i + 6) = 0.5 * dt * dt;
      A(i + 3, i + 6) = dt;
    }
    MatrixWrapper::SymmetricMatrix Q(9);  // Q_l per nominal step, here Δt = Δt_nom
    Q = 0.0;
    for (unsigned i = 1; i <= 9; ++i) Q(i, i) = params.q_step(i - 1);
    MatrixWrapper::ColumnVector zero9(9);
    zero9 = 0.0;
    system_pdf_ = std::make_unique<BFL::LinearAnalyticConditionalGaussian>(
        A, BFL::Gaussian(zero9, Q));
    system_ = std::make_unique<BFL::LinearAnalyticSystemModelGaussianUncertainty>(system_pdf_.get());

    MatrixWrapper::Matrix C(3, 9);  // Eq. 22
    C = 0.0;
    for (unsigned i = 1; i <= 3; ++i) C(i, i) = 1.0;
    MatrixWrapper::SymmetricMatrix R(3);
    R = 0.0;
    for (unsigned i = 1; i <= 3; ++i) R(i, i) = params.measurement_noise(i - 1);
    MatrixWrapper::ColumnVector zero3(3);
    zero3 = 0.0;
    measurement_pdf_ = std::make_unique<BFL::LinearAnalyticConditionalGaussian>(
        C, BFL::Gaussian(zero3, R));
    measurement_ = std::make_unique<BFL::LinearAnalyticMeasurementModelGaussianUncertainty>(
        measurement_pdf_.get());

    // The prior LinearKalmanFilter::initialize uses.
    MatrixWrapper::ColumnVector mu(9);
    mu = 0.0;
    MatrixWrapper::SymmetricMatrix P(9);
    P = 0.0;
    for (unsigned i = 1; i <= 3; ++i) {
      mu(i) = p0(i - 1);
      P(i, i) = params.measurement_noise(i - 1);
      P(i + 3, i + 3) = params.initial_velocity_std * params.initial_velocity_std;
      P(i + 6, i + 6) = params.initial_acceleration_std * params.initial_acceleration_std;
    }
    prior_ = std::make_unique<BFL::Gaussian>(mu, P);
    filter_ = std::make_unique<BFL::ExtendedKalmanFilter>(prior_.get());
    z_ = MatrixWrapper::ColumnVector(3);
  }

  /// Prediction and correction with a measured position.
  void update(const MatrixWrapper::ColumnVector& z) {
    filter_->Update(system_.get(), measurement_.get(), z);
  }
  void update(const Eigen::Vector3d& p) {
    for (unsigned i = 1; i <= 3; ++i) z_(i) = p(i - 1);
    update(z_);
  }
  /// The posterior mean, [p v a].
  Eigen::Matrix<double, 9, 1> state() const {
    const MatrixWrapper::ColumnVector mu = filter_->PostGet()->ExpectedValueGet();
    Eigen::Matrix<double, 9, 1> x;
    for (unsigned i = 1; i <= 9; ++i) x(i - 1) = mu(i);
    return x;
  }

 private:
  std::unique_ptr<BFL::LinearAnalyticConditionalGaussian> system_pdf_, measurement_pdf_;
  std::unique_ptr<BFL::LinearAnalyticSystemModelGaussianUncertainty> system_;
  std::unique_ptr<BFL::LinearAnalyticMeasurementModelGaussianUncertainty> measurement_;
  std::unique_ptr<BFL::Gaussian> prior_;
  std::unique_ptr<BFL::ExtendedKalmanFilter> filter_;
  MatrixWrapper::ColumnVector z_;
};

Eigen::Matrix<double, 9, 1> state_of(const loadcomp::estimation::LinearKalmanFilter<3>& f) {
  Eigen::Matrix<double, 9, 1> x;
  x << f.position(), f.velocity(), f.acceleration();
  return x;
}

/// Runs the whole stream through both filters; aborts unless they agree.
void verify_bfl_peer() {
  const auto& s = stream();
  const PaperLinear params;
  auto ours = paper_linear_filter(params);
  ours.initialize(s[0].p_base_flange);
  BflLinearFilter bfl(params, s[0].p_base_flange, kDt);
  double max_p = 0, max_v = 0, max_a = 0, max_a_rel = 0;
  for (std::size_t k = 1; k < s.size(); ++k) {
    ours.update(s[k].p_base_flange, kDt);
    bfl.update(s[k].p_base_flange);
    const Eigen::Matrix<double, 9, 1> d = state_of(ours) - bfl.state();
    max_p = std::max(max_p, d.head<3>().cwiseAbs().maxCoeff());
    max_v = std::max(max_v, d.segment<3>(3).cwiseAbs().maxCoeff());
    max_a = std::max(max_a, d.tail<3>().cwiseAbs().maxCoeff());
    max_a_rel = std::max(max_a_rel, d.tail<3>().norm() / std::max(1.0, ours.acceleration().norm()));
  }
  // stderr: stdout carries the benchmark results (--benchmark_format=json must stay JSON).
  std::fprintf(stderr, "BFL peer vs LinearKalmanFilter<3> over %zu steps: max |dp| %.2e m, "
               "|dv| %.2e m/s, |da| %.2e m/s^2\n", s.size(), max_p, max_v, max_a);
  if (!(max_p < 1e-9 && max_v < 1e-9 && max_a_rel < 1e-9)) {
    std::fprintf(stderr, "BFL peer disagrees with LinearKalmanFilter: aborting\n");
    std::abort();
  }
}

/// Index into the stream and a time that keeps increasing when the stream wraps around.
struct Cursor {
  std::size_t k = 1;
  double t_offset = 0.0;
  FlangePoseSample next() {
    const auto& s = stream();
    FlangePoseSample sample = s[k];
    sample.t += t_offset;
    if (++k == s.size()) {
      k = 0;
      t_offset += s.size() * kDt;
    }
    return sample;
  }
};

/// One filter alone, one update per iteration on the stream's positions or orientations.
template <typename Filter, typename Measurement>
void run_filter(benchmark::State& state, Filter filter, Measurement measurement) {
  const auto& s = stream();
  filter.initialize(measurement(s[0]));
  std::size_t k = 1;
  for (auto _ : state) {
    filter.update(measurement(s[k]), kDt);
    benchmark::DoNotOptimize(filter);
    if (++k == s.size()) k = 0;
  }
}

const auto position = [](const FlangePoseSample& x) { return x.p_base_flange; };
const auto orientation = [](const FlangePoseSample& x) { return x.q_base_flange; };

void BM_LinearKalmanFilterUpdate(benchmark::State& state) {
  run_filter(state, paper_linear_filter(PaperLinear{}), position);
}
BENCHMARK(BM_LinearKalmanFilterUpdate)->Name("BM_LinearKalmanFilter3Update");

void BM_LinearKalmanFilter4Update(benchmark::State& state) {
  loadcomp::estimation::LinearKalmanFilterParams<4> p;
  for (auto& axis : p.noise) axis.psd(3) = 200.0;
  run_filter(state, loadcomp::estimation::LinearKalmanFilter<4>(p), position);
}
BENCHMARK(BM_LinearKalmanFilter4Update);

void BM_BflLinearFilterUpdate(benchmark::State& state) {
  const auto& s = stream();
  std::vector<MatrixWrapper::ColumnVector> z(s.size(), MatrixWrapper::ColumnVector(3));
  for (std::size_t k = 0; k < s.size(); ++k)
    for (unsigned i = 1; i <= 3; ++i) z[k](i) = s[k].p_base_flange(i - 1);
  BflLinearFilter f(PaperLinear{}, s[0].p_base_flange, kDt);
  std::size_t k = 1;
  for (auto _ : state) {
    f.update(z[k]);
    if (++k == s.size()) k = 0;
  }
  benchmark::DoNotOptimize(f.state());
}
BENCHMARK(BM_BflLinearFilterUpdate);

void BM_QuaternionEkfUpdate(benchmark::State& state) {
  run_filter(state, loadcomp::estimation::QuaternionEkf({}, kDt), orientation);
}
BENCHMARK(BM_QuaternionEkfUpdate);

template <int N>
void run_error_state_filter(benchmark::State& state, loadcomp::estimation::Propagation propagation) {
  loadcomp::estimation::ErrorStateQuaternionFilterParams<N> p;
  p.propagation = propagation;
  for (auto& axis : p.noise) axis.psd(N - 1) = N == 4 ? 1000.0 : 10.0;
  run_filter(state, loadcomp::estimation::ErrorStateQuaternionFilter<N>(p), orientation);
}
void BM_ErrorStateQuaternionFilter3Update(benchmark::State& state,
                                          loadcomp::estimation::Propagation propagation) {
  run_error_state_filter<3>(state, propagation);
}
void BM_ErrorStateQuaternionFilter4Update(benchmark::State& state,
                                          loadcomp::estimation::Propagation propagation) {
  run_error_state_filter<4>(state, propagation);
}
BENCHMARK_CAPTURE(BM_ErrorStateQuaternionFilter3Update, eskf, loadcomp::estimation::Propagation::kExtended);
BENCHMARK_CAPTURE(BM_ErrorStateQuaternionFilter4Update, eskf, loadcomp::estimation::Propagation::kExtended);
BENCHMARK_CAPTURE(BM_ErrorStateQuaternionFilter3Update, ukf, loadcomp::estimation::Propagation::kUnscented);
BENCHMARK_CAPTURE(BM_ErrorStateQuaternionFilter4Update, ukf, loadcomp::estimation::Propagation::kUnscented);

/// The whole differentiator (frame composition, both filters, the σ) in one variant.
void BM_PoseDifferentiatorUpdate(benchmark::State& state, DifferentiatorModel model,
                                 AngularFilter filter,
                                 DifferentiatorSigma sigma = DifferentiatorSigma::kFilter) {
  PoseDifferentiatorParams params;
  params.nominal_dt = kDt;
  params.model = model;
  params.angular.filter = filter;
  params.sigma = sigma;
  PoseDifferentiator d(params);
  d.update(stream()[0]);
  Cursor cursor;
  for (auto _ : state) {
    benchmark::DoNotOptimize(d.update(cursor.next()));
    benchmark::DoNotOptimize(d.estimate());
  }
}
BENCHMARK_CAPTURE(BM_PoseDifferentiatorUpdate, paper/ekf, DifferentiatorModel::kPaper, AngularFilter::kEkf);
BENCHMARK_CAPTURE(BM_PoseDifferentiatorUpdate, paper/eskf, DifferentiatorModel::kPaper, AngularFilter::kEskf);
BENCHMARK_CAPTURE(BM_PoseDifferentiatorUpdate, paper/ukf, DifferentiatorModel::kPaper, AngularFilter::kUkf);
BENCHMARK_CAPTURE(BM_PoseDifferentiatorUpdate, constant_acceleration/eskf,
                  DifferentiatorModel::kConstantAcceleration, AngularFilter::kEskf);
BENCHMARK_CAPTURE(BM_PoseDifferentiatorUpdate, constant_acceleration/ukf,
                  DifferentiatorModel::kConstantAcceleration, AngularFilter::kUkf);
BENCHMARK_CAPTURE(BM_PoseDifferentiatorUpdate, constant_jerk/eskf, DifferentiatorModel::kConstantJerk,
                  AngularFilter::kEskf);
BENCHMARK_CAPTURE(BM_PoseDifferentiatorUpdate, constant_jerk/ukf, DifferentiatorModel::kConstantJerk,
                  AngularFilter::kUkf);
BENCHMARK_CAPTURE(BM_PoseDifferentiatorUpdate, constant_jerk/eskf/sigma_error,
                  DifferentiatorModel::kConstantJerk, AngularFilter::kEskf, DifferentiatorSigma::kError);

/// With the servo model: command (the reference, here the pose itself) and update per cycle.
void BM_PoseDifferentiatorServoCycle(benchmark::State& state) {
  PoseDifferentiatorParams params;
  params.nominal_dt = kDt;
  params.model = DifferentiatorModel::kConstantAcceleration;
  params.angular.filter = AngularFilter::kEskf;
  params.sigma = DifferentiatorSigma::kFilter;
  params.servo.enabled = true;
  PoseDifferentiator d(params);
  d.update(stream()[0]);
  Cursor cursor;
  for (auto _ : state) {
    const auto& sample = cursor.next();
    benchmark::DoNotOptimize(d.update(sample));
    benchmark::DoNotOptimize(d.command(sample));
    benchmark::DoNotOptimize(d.estimate());
  }
}
BENCHMARK(BM_PoseDifferentiatorServoCycle);

/// With an IMU (eskf, σ of the filters; arg 0 the paper's model, 1 constant_jerk): one IMU
/// sample and one pose update per cycle, both filters corrected by the gyro and the
/// accelerometer.
void BM_PoseDifferentiatorImuCycle(benchmark::State& state) {
  PoseDifferentiatorParams params;
  params.nominal_dt = kDt;
  params.model = state.range(0) == 1 ? DifferentiatorModel::kConstantJerk : DifferentiatorModel::kPaper;
  params.angular.filter = AngularFilter::kEskf;
  params.sigma = DifferentiatorSigma::kFilter;
  params.imu.enabled = true;
  PoseDifferentiator d(params);
  d.update(stream()[0]);
  Cursor cursor;
  loadcomp::ImuSample imu{0.0, Eigen::Vector3d(0.01, -0.02, 0.03), Eigen::Vector3d(0.1, 0.2, 9.81)};
  for (auto _ : state) {
    const auto& sample = cursor.next();
    imu.t = sample.t - 1e-4;
    benchmark::DoNotOptimize(d.imu(imu));
    benchmark::DoNotOptimize(d.update(sample));
    benchmark::DoNotOptimize(d.estimate());
  }
}
BENCHMARK(BM_PoseDifferentiatorImuCycle)->Arg(0)->Arg(1);

void BM_KdlDifferentiatorUpdate(benchmark::State& state) {
  loadcomp::baseline::KdlDifferentiator d({});
  d.update(stream()[0]);
  Cursor cursor;
  for (auto _ : state) {
    benchmark::DoNotOptimize(d.update(cursor.next()));
    benchmark::DoNotOptimize(d.estimate());
  }
}
BENCHMARK(BM_KdlDifferentiatorUpdate);

}  // namespace

int main(int argc, char** argv) {
  verify_bfl_peer();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
