#include "loadcomp/estimation/smoother.hpp"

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
