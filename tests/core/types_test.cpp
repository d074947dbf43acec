#include "loadcomp/core/types.hpp"

#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "support/allocation_counter.hpp"

namespace loadcomp {
namespace {

// Poses spread over every orientation, within a metre of the origin.
std::vector<Pose> poses() {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Pose> out;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector4d q(n(rng), n(rng), n(rng), n(rng));
    out.push_back({Eigen::Vector3d(u(rng), u(rng), u(rng)),
                   Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized()});
  }
  return out;
}

Eigen::Isometry3d isometry(const Pose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = pose.q.toRotationMatrix();
  T.translation() = pose.p;
  return T;
}

// Equal as transforms: q and −q are the same rotation.
void expect_same(const Pose& a, const Pose& b, double tolerance) {
  EXPECT_LT((a.p - b.p).norm(), tolerance);
  EXPECT_LT(a.q.angularDistance(b.q), tolerance);
}

TEST(Pose, TheIdentityIsNeutralAndTheInverseUndoes) {
  const Pose identity;
  for (const Pose& a : poses()) {
    expect_same(compose(identity, a), a, 1e-15);
    expect_same(compose(a, identity), a, 1e-15);
    expect_same(compose(a, inverse(a)), identity, 1e-14);
    expect_same(compose(inverse(a), a), identity, 1e-14);
    expect_same(inverse(inverse(a)), a, 1e-14);
  }
}

TEST(Pose, CompositionIsAssociative) {
  const std::vector<Pose> p = poses();
  for (std::size_t i = 0; i + 2 < p.size(); ++i) {
    const Pose &a = p[i], &b = p[i + 1], &c = p[i + 2];
    expect_same(compose(compose(a, b), c), compose(a, compose(b, c)), 1e-14);
    // (a ⊗ b)⁻¹ = b⁻¹ ⊗ a⁻¹
    expect_same(inverse(compose(a, b)), compose(inverse(b), inverse(a)), 1e-14);
  }
}

TEST(Pose, AgreesWithEigenIsometry) {
  const std::vector<Pose> p = poses();
  const Eigen::Vector3d x_c(0.3, -0.2, 0.7);
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const Pose& a_b = p[i];
    const Pose& b_c = p[i + 1];
    const Eigen::Isometry3d T_a_c = isometry(a_b) * isometry(b_c);
    EXPECT_LT((isometry(compose(a_b, b_c)).matrix() - T_a_c.matrix()).norm(), 1e-14);
    EXPECT_LT((isometry(inverse(a_b)).matrix() - isometry(a_b).inverse().matrix()).norm(), 1e-14);
    // x_a = R_a_b·x_b + p_a_b, applied twice.
    const Eigen::Vector3d x_b = b_c.q * x_c + b_c.p;
    const Pose a_c = compose(a_b, b_c);
    EXPECT_LT((a_c.q * x_c + a_c.p - (a_b.q * x_b + a_b.p)).norm(), 1e-14);
  }
}

TEST(Pose, ComposedQuaternionsStayUnit) {
  const std::vector<Pose> p = poses();
  Pose chain;
  for (int k = 0; k < 100000; ++k) chain = compose(chain, p[static_cast<std::size_t>(k) % p.size()]);
  EXPECT_NEAR(chain.q.norm(), 1.0, 1e-15);
}

TEST(Pose, ComposeAndInverseNeitherAllocateNorThrow) {
  static_assert(noexcept(compose(std::declval<const Pose&>(), std::declval<const Pose&>())));
  static_assert(noexcept(inverse(std::declval<const Pose&>())));
  const std::vector<Pose> p = poses();
  test::AllocationCounter allocations;
  Pose chain;
  for (const Pose& a : p) chain = compose(inverse(chain), a);
  EXPECT_EQ(allocations.count(), 0u);
  EXPECT_TRUE(chain.p.allFinite());
}

}  // namespace
}  // namespace loadcomp
