#include "loadcomp/estimation/smoother.hpp"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "estimation/variants.hpp"
#include "loadcomp/sim/pose_noise.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::estimation {
namespace {

using test::Variant;

std::vector<FlangePoseSample> noisy_poses(const trajectory::Trajectory& trajectory) {
  sim::PoseNoise noise(10e-6, 1e-5, 12);
  std::vector<FlangePoseSample> poses;
  for (int k = 0; k * 0.002 <= trajectory.duration(); ++k) {
    const trajectory::TrajectoryPoint x = trajectory.at(k * 0.002);
    poses.push_back({x.t, noise.position(x.p_base), noise.orientation(x.q_base)});
  }
  return poses;
}

struct Errors {
  double a = 0.0, domega = 0.0, a_lagged = 0.0;  // RMS of the error norms after 1.5 s
};

Errors errors(const PoseDerivativeTrack& track, const trajectory::Trajectory& trajectory) {
  Errors e;
  int n = 0;
  for (std::size_t k = 0; k < track.estimates.size(); ++k) {
    const PoseDerivatives& x = track.estimates[k];
    if (x.t < 1.5 || x.t > trajectory.duration() - 0.5) continue;
    e.a += (x.a_base_sensor - trajectory.at(x.t).a_base).squaredNorm();
    e.domega += (x.domega_sensor - trajectory.at(x.t).domega_body).squaredNorm();
    e.a_lagged += (x.a_base_sensor - trajectory.at(x.t - 0.002).a_base).squaredNorm();
    ++n;
  }
  e.a = std::sqrt(e.a / n);
  e.domega = std::sqrt(e.domega / n);
  e.a_lagged = std::sqrt(e.a_lagged / n);
  return e;
}

TEST(Smoother, EveryModelSmoothsWithoutLag) {
  // The RTS smoother on each model: more accurate than the causal filter, and not delayed (a
  // 2 ms shift of the truth makes its error larger).
  const trajectory::SinusoidTrajectory trajectory = trajectory::SinusoidTrajectory::standard();
  const std::vector<FlangePoseSample> poses = noisy_poses(trajectory);
  for (const Variant& v : test::variants()) {
    const Errors f = errors(filter_pose_derivatives(poses, v.params), trajectory);
    const Errors s = errors(smooth_pose_derivatives(poses, v.params), trajectory);
    std::printf("%-28s filtered a %.4f dw %.4f | smoothed a %.4f dw %.4f (a vs truth 2 ms ago %.4f)\n",
                v.name.c_str(), f.a, f.domega, s.a, s.domega, s.a_lagged);
    EXPECT_LT(s.a, 0.5 * f.a) << v.name;
    EXPECT_LT(s.domega, 0.5 * f.domega) << v.name;
    EXPECT_LT(s.a, s.a_lagged) << v.name;
  }
}

TEST(Smoother, AFixedLagOfAFewSamplesTradesLagForNoise) {
  // The default model's estimate of sample k smoothed over samples k − 300 … k + L: the
  // fixed-lag smoother of lag L (L·2 ms late) that an online differentiator could run. Every
  // 25th sample after 1.5 s of both standard trajectories is scored against its own truth.
  const trajectory::SinusoidTrajectory sinusoid = trajectory::SinusoidTrajectory::standard();
  const trajectory::MinimumJerkTrajectory moves = trajectory::MinimumJerkTrajectory::standard();
  const PoseDifferentiatorParams params;
  constexpr std::size_t kWindow = 300;
  for (const trajectory::Trajectory* trajectory :
       {static_cast<const trajectory::Trajectory*>(&sinusoid),
        static_cast<const trajectory::Trajectory*>(&moves)}) {
    const std::vector<FlangePoseSample> poses = noisy_poses(*trajectory);
    std::vector<Errors> by_lag;
    for (const std::size_t lag : {0, 2, 5}) {
      Errors e;
      int n = 0;
      for (std::size_t k = 750; k + lag < poses.size(); k += 25) {
        const std::vector<FlangePoseSample> window(poses.begin() + static_cast<std::ptrdiff_t>(k - kWindow),
                                                   poses.begin() + static_cast<std::ptrdiff_t>(k + lag + 1));
        const PoseDerivatives x = smooth_pose_derivatives(window, params).estimates[kWindow];
        e.a += (x.a_base_sensor - trajectory->at(x.t).a_base).squaredNorm();
        e.domega += (x.domega_sensor - trajectory->at(x.t).domega_body).squaredNorm();
        ++n;
      }
      e.a = std::sqrt(e.a / n);
      e.domega = std::sqrt(e.domega / n);
      std::printf("%s, lag %zu samples: a %.4f m/s^2, dw %.4f rad/s^2\n",
                  trajectory == &sinusoid ? "sinusoid" : "minimum-jerk moves", lag, e.a, e.domega);
      by_lag.push_back(e);
    }
    // Measured (lag 0, 2, 5): sinusoid a 0.082, 0.066, 0.050, dw 0.151, 0.117, 0.077; moves
    // a 0.146, 0.124, 0.094, dw 0.346, 0.274, 0.174 (each window's filter restarts 0.6 s back:
    // lag 0 is above the causal filter's 0.124 and 0.253 on the moves).
    for (std::size_t i = 1; i < by_lag.size(); ++i) {
      EXPECT_LT(by_lag[i].a, 0.9 * by_lag[i - 1].a);
      EXPECT_LT(by_lag[i].domega, 0.9 * by_lag[i - 1].domega);
    }
  }
}

TEST(Smoother, RestartsEndSegmentsAndRejectedSamplesRepeat) {
  const trajectory::SinusoidTrajectory trajectory = trajectory::SinusoidTrajectory::standard(6.0);
  std::vector<FlangePoseSample> poses = noisy_poses(trajectory);
  std::vector<FlangePoseSample> gapped;
  for (const FlangePoseSample& p : poses)
    if (p.t < 2.0 || p.t > 2.7) gapped.push_back(p);  // a 0.7 s gap: the filters restart
  gapped[300].q_base_flange.coeffs() *= 3.0;           // rejected
  const PoseDerivativeTrack track = smooth_pose_derivatives(gapped, PoseDifferentiatorParams{});
  ASSERT_EQ(track.estimates.size(), gapped.size());
  EXPECT_EQ(track.status[0], Status::kInitialized);
  EXPECT_EQ(track.status[300], Status::kBadQuaternion);
  EXPECT_EQ(track.estimates[300].a_base_sensor, track.estimates[299].a_base_sensor);
  int restarts = 0;
  for (std::size_t k = 0; k < gapped.size(); ++k) {
    restarts += track.status[k] == Status::kInitialized;
    EXPECT_TRUE(track.estimates[k].all_finite()) << k;
  }
  EXPECT_EQ(restarts, 2);
}

}  // namespace
}  // namespace loadcomp::estimation
